<?xml version="1.0"?>
<!-- A robot element with nothing in it: no links, no joints. -->
<robot name="empty"/>

<?xml version="1.0"?>
<!-- A xacro template given by its own name. -->
<robot name="x" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:include filename="arm.xacro"/>
</robot>

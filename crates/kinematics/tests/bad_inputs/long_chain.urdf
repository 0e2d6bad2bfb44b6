<?xml version="1.0"?>
<!-- A chain of 65 revolute joints: above the limit of 64 joints in one arm. -->
<robot name="snake">
  <link name="l0"/>
  <link name="l1"/>
  <link name="l2"/>
  <link name="l3"/>
  <link name="l4"/>
  <link name="l5"/>
  <link name="l6"/>
  <link name="l7"/>
  <link name="l8"/>
  <link name="l9"/>
  <link name="l10"/>
  <link name="l11"/>
  <link name="l12"/>
  <link name="l13"/>
  <link name="l14"/>
  <link name="l15"/>
  <link name="l16"/>
  <link name="l17"/>
  <link name="l18"/>
  <link name="l19"/>
  <link name="l20"/>
  <link name="l21"/>
  <link name="l22"/>
  <link name="l23"/>
  <link name="l24"/>
  <link name="l25"/>
  <link name="l26"/>
  <link name="l27"/>
  <link name="l28"/>
  <link name="l29"/>
  <link name="l30"/>
  <link name="l31"/>
  <link name="l32"/>
  <link name="l33"/>
  <link name="l34"/>
  <link name="l35"/>
  <link name="l36"/>
  <link name="l37"/>
  <link name="l38"/>
  <link name="l39"/>
  <link name="l40"/>
  <link name="l41"/>
  <link name="l42"/>
  <link name="l43"/>
  <link name="l44"/>
  <link name="l45"/>
  <link name="l46"/>
  <link name="l47"/>
  <link name="l48"/>
  <link name="l49"/>
  <link name="l50"/>
  <link name="l51"/>
  <link name="l52"/>
  <link name="l53"/>
  <link name="l54"/>
  <link name="l55"/>
  <link name="l56"/>
  <link name="l57"/>
  <link name="l58"/>
  <link name="l59"/>
  <link name="l60"/>
  <link name="l61"/>
  <link name="l62"/>
  <link name="l63"/>
  <link name="l64"/>
  <link name="l65"/>
  <joint name="j0" type="revolute"><parent link="l0"/><child link="l1"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j1" type="revolute"><parent link="l1"/><child link="l2"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j2" type="revolute"><parent link="l2"/><child link="l3"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j3" type="revolute"><parent link="l3"/><child link="l4"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j4" type="revolute"><parent link="l4"/><child link="l5"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j5" type="revolute"><parent link="l5"/><child link="l6"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j6" type="revolute"><parent link="l6"/><child link="l7"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j7" type="revolute"><parent link="l7"/><child link="l8"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j8" type="revolute"><parent link="l8"/><child link="l9"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j9" type="revolute"><parent link="l9"/><child link="l10"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j10" type="revolute"><parent link="l10"/><child link="l11"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j11" type="revolute"><parent link="l11"/><child link="l12"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j12" type="revolute"><parent link="l12"/><child link="l13"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j13" type="revolute"><parent link="l13"/><child link="l14"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j14" type="revolute"><parent link="l14"/><child link="l15"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j15" type="revolute"><parent link="l15"/><child link="l16"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j16" type="revolute"><parent link="l16"/><child link="l17"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j17" type="revolute"><parent link="l17"/><child link="l18"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j18" type="revolute"><parent link="l18"/><child link="l19"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j19" type="revolute"><parent link="l19"/><child link="l20"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j20" type="revolute"><parent link="l20"/><child link="l21"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j21" type="revolute"><parent link="l21"/><child link="l22"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j22" type="revolute"><parent link="l22"/><child link="l23"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j23" type="revolute"><parent link="l23"/><child link="l24"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j24" type="revolute"><parent link="l24"/><child link="l25"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j25" type="revolute"><parent link="l25"/><child link="l26"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j26" type="revolute"><parent link="l26"/><child link="l27"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j27" type="revolute"><parent link="l27"/><child link="l28"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j28" type="revolute"><parent link="l28"/><child link="l29"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j29" type="revolute"><parent link="l29"/><child link="l30"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j30" type="revolute"><parent link="l30"/><child link="l31"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j31" type="revolute"><parent link="l31"/><child link="l32"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j32" type="revolute"><parent link="l32"/><child link="l33"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j33" type="revolute"><parent link="l33"/><child link="l34"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j34" type="revolute"><parent link="l34"/><child link="l35"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j35" type="revolute"><parent link="l35"/><child link="l36"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j36" type="revolute"><parent link="l36"/><child link="l37"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j37" type="revolute"><parent link="l37"/><child link="l38"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j38" type="revolute"><parent link="l38"/><child link="l39"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j39" type="revolute"><parent link="l39"/><child link="l40"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j40" type="revolute"><parent link="l40"/><child link="l41"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j41" type="revolute"><parent link="l41"/><child link="l42"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j42" type="revolute"><parent link="l42"/><child link="l43"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j43" type="revolute"><parent link="l43"/><child link="l44"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j44" type="revolute"><parent link="l44"/><child link="l45"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j45" type="revolute"><parent link="l45"/><child link="l46"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j46" type="revolute"><parent link="l46"/><child link="l47"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j47" type="revolute"><parent link="l47"/><child link="l48"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j48" type="revolute"><parent link="l48"/><child link="l49"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j49" type="revolute"><parent link="l49"/><child link="l50"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j50" type="revolute"><parent link="l50"/><child link="l51"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j51" type="revolute"><parent link="l51"/><child link="l52"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j52" type="revolute"><parent link="l52"/><child link="l53"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j53" type="revolute"><parent link="l53"/><child link="l54"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j54" type="revolute"><parent link="l54"/><child link="l55"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j55" type="revolute"><parent link="l55"/><child link="l56"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j56" type="revolute"><parent link="l56"/><child link="l57"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j57" type="revolute"><parent link="l57"/><child link="l58"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j58" type="revolute"><parent link="l58"/><child link="l59"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j59" type="revolute"><parent link="l59"/><child link="l60"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j60" type="revolute"><parent link="l60"/><child link="l61"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j61" type="revolute"><parent link="l61"/><child link="l62"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j62" type="revolute"><parent link="l62"/><child link="l63"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j63" type="revolute"><parent link="l63"/><child link="l64"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j64" type="revolute"><parent link="l64"/><child link="l65"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
</robot>

<?xml version="1.0"?>
<system name="f18-engines">
 <!--
  Two GE F404 engines of the nnfc-gym F/A-18 (written by tools/build_f18.py).

  Input: fcs/throttle-cmd-norm, the power lever angle over 130 deg
  (0 = off stop, 0.238 = idle PLA 31 deg,
  0.669 = military PLA 87 deg, 1 = maximum afterburner).
  Power-lever dynamics (F404 simple real-time model): rate limit
  26.81 PLA deg/s in afterburner (19.03 dry), then a first-order lag,
  time constant 0.55 s in afterburner (0.625 s dry).
  Thrust per engine = maximum-afterburner thrust(Mach, altitude) x fraction(PLA).
  Thrust fraction: idle 0.04 and military 0.67 of maximum afterburner (F404-GE-400 ratings,
  600 / 10,700 / 16,000 lbf sea-level static), taken independent of Mach and altitude.
  Maximum-afterburner thrust: the F404 model's table to Mach 0.9. Beyond it (assumption): each
  altitude row keeps the slope of its last segment (0.8 to 0.9) to Mach 1.2, half that slope to
  Mach 1.4 (ram recovery rising, inlet pressure recovery falling), then holds to Mach 1.6.
 -->
 <property value="0.8"> fcs/throttle-cmd-norm </property>
 <channel name="engines">
  <switch name="propulsion/pla-rate-limit">
   <default value="0.20623077"/>
   <test logic="AND" value="0.14638462">
     propulsion/pla-norm LE 0.66923077
     fcs/throttle-cmd-norm LE 0.66923077
   </test>
  </switch>
  <switch name="propulsion/pla-lag">
   <default value="1.8181818"/>
   <test logic="AND" value="1.6">
     propulsion/pla-norm LE 0.66923077
   </test>
  </switch>
  <actuator name="propulsion/pla">
   <input> fcs/throttle-cmd-norm </input>
   <lag> propulsion/pla-lag </lag>
   <rate_limit> propulsion/pla-rate-limit </rate_limit>
   <clipto> <min> 0 </min> <max> 1 </max> </clipto>
   <output> propulsion/pla-norm </output>
  </actuator>
  <fcs_function name="propulsion/thrust-fraction">
   <function>
     <table>
       <independentVar>propulsion/pla-norm</independentVar>
       <tableData>
                  0           0.04
         0.23846154           0.04
         0.66923077           0.67
         0.67692308           0.72
                  1              1
       </tableData>
     </table>
   </function>
  </fcs_function>
  <fcs_function name="propulsion/max-thrust-per-engine-lbs">
   <function>
     <table>
       <independentVar lookup="row">velocities/mach</independentVar>
       <independentVar lookup="column">position/h-sl-ft</independentVar>
       <tableData>
                             0      10000      20000      30000      35000      40000      50000
                  0      16000      12160       8580       5410       4105       3158       1837
                0.1      16000      12225       8664       5465       4143       3225       1863
                0.2      16250      12560       8775       5614       4278       3263       1907
                0.3      17180      13310       9332       6004       4573       3547       2102
                0.4      18230      14140       9873       6461       4927       3811       2338
                0.5      19230      15030      10580       7088       5378       4128       2529
                0.6      20330      15760      11420       7740       5890       4546       2744
                0.7      21940      17030      12430       8474       6674       5107       3040
                0.8      23290      18370      13510       9288       7512       5715       3395
                0.9      23810      19890      14710      10220       8211       6445       3762
                  1      24330      21410      15910      11152       8910       7175       4129
                1.1      24850      22930      17110      12084       9609       7905       4496
                1.2      25370      24450      18310      13016      10308       8635       4863
                1.3      25630      25210      18910      13482    10657.5       9000     5046.5
                1.4      25890      25970      19510      13948      11007       9365       5230
                1.6      25890      25970      19510      13948      11007       9365       5230
       </tableData>
     </table>
   </function>
  </fcs_function>
  <fcs_function name="propulsion/left-engine/thrust">
   <function>
    <product>
     <property> propulsion/max-thrust-per-engine-lbs </property>
     <property> propulsion/thrust-fraction </property>
    </product>
   </function>
   <output> propulsion/left-engine/thrust-lbs </output>
  </fcs_function>
  <fcs_function name="propulsion/right-engine/thrust">
   <function>
    <product>
     <property> propulsion/max-thrust-per-engine-lbs </property>
     <property> propulsion/thrust-fraction </property>
    </product>
   </function>
   <output> propulsion/right-engine/thrust-lbs </output>
  </fcs_function>
 </channel>
</system>

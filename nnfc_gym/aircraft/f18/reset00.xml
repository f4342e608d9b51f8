<?xml version="1.0"?>
<!-- Canonical initial condition of the nnfc-gym F/A-18. The plant loads it before every reset so
     that JSBSim's initial-condition object starts from the same state whatever it flew before;
     the requested condition is then set on top of it (nnfc_gym.plant.f18). -->
<initialize name="reset00">
  <latitude unit="DEG"> 0.0 </latitude>
  <longitude unit="DEG"> 0.0 </longitude>
  <altitude unit="FT"> 10000.0 </altitude>
  <vt unit="FT/SEC"> 650.0 </vt>
  <alpha unit="DEG"> 0.0 </alpha>
  <beta unit="DEG"> 0.0 </beta>
  <gamma unit="DEG"> 0.0 </gamma>
  <phi unit="DEG"> 0.0 </phi>
  <psi unit="DEG"> 0.0 </psi>
</initialize>

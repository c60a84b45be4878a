<mujoco model="tdfg scene">
  <!-- Presentation only: the gyro model file carries the physics. -->
  <include file="sdg1_3gimbal.xml"/>
  <visual>
    <global azimuth="120" elevation="-25"/>
    <headlight ambient="0.4 0.4 0.4" diffuse="0.6 0.6 0.6"/>
  </visual>
  <worldbody>
    <light pos="0 -0.3 0.4" dir="0 0.6 -0.8"/>
    <camera name="oblique" pos="0.12 -0.12 0.1" xyaxes="0.707 0.707 0 -0.4 0.4 0.82"/>
  </worldbody>
</mujoco>

<mujoco model="rh2 scene">
  <include file="rh2.xml"/>

  <compiler angle="radian"/>

  <worldbody>
    <geom name="floor" size="0 0 0.05" type="plane" contype="0" rgba="0.82 0.84 0.86 1"/>
    <light name="sun" pos="0 -1 3" dir="0 0.3 -1" type="directional"/>
  </worldbody>
</mujoco>

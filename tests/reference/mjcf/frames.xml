<!-- kane's own test model (tests/mjcf.rs): <frame> elements placing bodies and geoms, nested,
     with a childclass. -->
<mujoco model="frames">
  <default>
    <default class="y"><joint axis="0 1 0"/><geom type="capsule"/></default>
  </default>
  <worldbody>
    <frame pos="0 0 1" euler="10 0 0">
      <body name="upper" pos="0.1 0 0" euler="0 0 20">
        <joint name="shoulder" axis="1 0 0" pos="0 0 0.05"/>
        <geom type="sphere" size="0.1"/>
        <frame pos="0.2 0 0" quat="1 0 1 0" childclass="y">
          <geom size="0.03 0.1" pos="0 0.05 0"/>
          <frame pos="0 0 0.1" axisangle="0 0 1 30">
            <body name="lower" pos="0.05 0 0">
              <joint name="elbow"/>
              <geom size="0.02 0.2" euler="0 90 0"/>
            </body>
          </frame>
        </frame>
      </body>
    </frame>
  </worldbody>
</mujoco>

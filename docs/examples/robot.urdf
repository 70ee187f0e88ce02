<?xml version="1.0"?>
<!-- A small planar arm for docs/extras.md: three revolute joints about z, the first lifted
     0.1 above the base, a fixed tool at the end of link 3, and a camera on link 2 (so the tree
     branches: the chain is named by tip="tool"). Link lengths 0.4, 0.3, 0.2. -->
<robot name="docs_arm">
  <link name="base_link" />
  <link name="link1" />
  <link name="link2" />
  <link name="link3" />
  <link name="tool" />
  <link name="camera" />
  <joint name="shoulder" type="revolute">
    <parent link="base_link" />
    <child link="link1" />
    <origin xyz="0 0 0.1" rpy="0 0 0" />
    <axis xyz="0 0 1" />
    <limit lower="-2.9" upper="2.9" effort="10" velocity="2" />
  </joint>
  <joint name="elbow" type="revolute">
    <parent link="link1" />
    <child link="link2" />
    <origin xyz="0.4 0 0" rpy="0 0 0" />
    <axis xyz="0 0 1" />
    <limit lower="-2.0" upper="2.0" effort="10" velocity="2" />
  </joint>
  <joint name="wrist" type="continuous">
    <parent link="link2" />
    <child link="link3" />
    <origin xyz="0.3 0 0" rpy="0 0 0" />
    <axis xyz="0 0 1" />
  </joint>
  <joint name="tool_joint" type="fixed">
    <parent link="link3" />
    <child link="tool" />
    <origin xyz="0.2 0 0" rpy="0 0 0" />
  </joint>
  <joint name="camera_joint" type="fixed">
    <parent link="link2" />
    <child link="camera" />
    <origin xyz="0.15 0 0.05" rpy="0 0 0" />
  </joint>
</robot>

<!-- rb5 on a robot's ROS graph (docs/ros.md): the rb5 node with the robot's configuration. It
     expects the RealSense driver's depth stream and RTAB-Map's tf (map -> odom -> base_link);
     launch/rb5_realsense_rtabmap.launch starts those too. -->
<launch>
  <arg name="config" default="" doc="the core's YAML (docs/core.md); empty = defaults"/>
  <arg name="output" default="cmd_vel" doc="cmd_vel (another base controller) or motor_link"/>
  <arg name="serial_device" default="/dev/rb5-teensy" doc="output motor_link: the Teensy"/>
  <arg name="cloud" default="false" doc="plan on the PointCloud2 instead of the depth image"/>
  <arg name="use_sim_time" default="false"/>
  <arg name="rviz" default="false" doc="also start RViz with rviz/rb5.rviz (grid, plan, path, tf, camera)"/>
  <param name="/use_sim_time" value="$(arg use_sim_time)"/>

  <node pkg="rb5" type="rb5_ros_node" name="rb5" output="screen" required="true">
    <param name="config" value="$(arg config)"/>
    <param name="output" value="$(arg output)"/>
    <param name="serial_device" value="$(arg serial_device)"/>
    <param name="depth_topic" value="/camera/depth/image_rect_raw"/>
    <param name="camera_info_topic" value="/camera/depth/camera_info"/>
    <param name="cloud_topic" value="/camera/depth/color/points" if="$(arg cloud)"/>
    <param name="camera_mount" value="auto"/>
    <param name="map_frame" value="map"/>
    <param name="odom_frame" value="odom"/>
    <param name="base_frame" value="base_link"/>
    <param name="frame_age_limit_s" value="0.5"/>
    <param name="control_rate_hz" value="20"/>
  </node>

  <node pkg="rviz" type="rviz" name="rb5_rviz" args="-d $(dirname)/../rviz/rb5.rviz" if="$(arg rviz)"/>
</launch>

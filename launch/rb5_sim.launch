<!-- The whole graph with no hardware (docs/ros.md): the simulator node publishes the camera and
     the pose as realsense2_camera and rtabmap_ros would, on simulated time; rb5 explores. -->
<launch>
  <arg name="world" default="hallway-loop"/>
  <arg name="max_time_s" default="600"/>
  <arg name="realtime_factor" default="1.0"/>
  <arg name="rviz" default="false" doc="also start RViz with rviz/rb5.rviz"/>
  <arg name="person" default="true" doc="the simulator's scripted person answers help requests"/>
  <param name="/use_sim_time" value="true"/>
  <node pkg="rb5" type="rb5_sim_node" name="rb5_sim" output="screen" required="true">
    <param name="world" value="$(arg world)"/>
    <param name="max_time_s" value="$(arg max_time_s)"/>
    <param name="realtime_factor" value="$(arg realtime_factor)"/>
    <param name="person" value="$(arg person)"/>
  </node>
  <include file="$(dirname)/rb5.launch">
    <arg name="use_sim_time" value="true"/>
    <arg name="rviz" value="$(arg rviz)"/>
  </include>
</launch>

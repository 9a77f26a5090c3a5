<!-- Example (not run in CI: realsense2_camera and rtabmap_ros are not in Debian; install them
     from ROS Noetic on the robot's Jetson). The D435 driver, RTAB-Map with its own visual
     odometry, and rb5. What rb5 needs from them:
       - realsense2_camera: the depth stream (/camera/depth/image_rect_raw, 16UC1 in mm, with
         /camera/depth/camera_info) and its tf tree (camera_link -> camera_depth_optical_frame);
         the mount base_link -> camera_link below (measure it on the robot);
         align_depth on for RTAB-Map's RGB-D input; rb5 keeps the unaligned depth stream, with
         the depth sensor's own intrinsics and optical frame (camera_mount auto takes it from tf).
       - rtabmap_ros: map -> odom (and rgbd_odometry's odom -> base_link), with
         Grid/FromDepth true so its own grid comes from the same depth.
     rb5 detects loop closures from the jumps of map -> odom. -->
<launch>
  <arg name="config" default=""/>
  <arg name="output" default="motor_link"/>
  <!-- The camera mount on the robot: x y z yaw pitch roll (pitch positive = down). -->
  <arg name="camera_mount" default="0.25 0 0.45 0 0.2269 0"/>
  <arg name="rviz" default="false" doc="also start RViz with rviz/rb5.rviz"/>
  <arg name="rb5" default="true"
       doc="start rb5_ros_node; false: the sensors only, for `rb5 robot --ros` (deploy/rb5-ros.service)"/>

  <include file="$(find realsense2_camera)/launch/rs_camera.launch">
    <arg name="align_depth" value="true"/>
    <arg name="enable_color" value="true"/>
    <arg name="enable_pointcloud" value="false"/>
    <arg name="depth_width" value="640"/>
    <arg name="depth_height" value="480"/>
    <arg name="depth_fps" value="30"/>
  </include>
  <node pkg="tf2_ros" type="static_transform_publisher" name="camera_mount"
        args="$(arg camera_mount) base_link camera_link"/>

  <include file="$(find rtabmap_ros)/launch/rtabmap.launch">
    <arg name="rtabmap_args" value="--delete_db_on_start --Grid/FromDepth true"/>
    <arg name="depth_topic" value="/camera/aligned_depth_to_color/image_raw"/>
    <arg name="rgb_topic" value="/camera/color/image_raw"/>
    <arg name="camera_info_topic" value="/camera/color/camera_info"/>
    <arg name="frame_id" value="base_link"/>
    <arg name="odom_frame_id" value="odom"/>
    <arg name="map_frame_id" value="map"/>
    <arg name="approx_sync" value="true"/>
    <arg name="rviz" value="false"/>
    <arg name="rtabmapviz" value="false"/>
  </include>

  <include file="$(dirname)/rb5.launch" if="$(arg rb5)">
    <arg name="config" value="$(arg config)"/>
    <arg name="output" value="$(arg output)"/>
    <arg name="rviz" value="$(arg rviz)"/>
  </include>
</launch>

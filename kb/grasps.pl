/*  kb/grasps.pl -- how the robot holds things: grasps by object type, and the robot's
    arms and camera for the reaching predicates (reachable/3, reachable_arm/4,
    blocking/4, poses_for_reaching/3, look_at/2; builtins/WORLD.md, "Reaching").

    A grasp is where the gripper's tool frame goes (the PR2's ?_gripper_tool_frame,
    between the finger pads: x is the approach direction, the fingers close along y,
    z = x cross y), written in the object's grasp frame: the object's own frame turned
    about its z axis so that x points away from the robot (y to the robot's left, z up
    for an upright object). A round object (a cylinder or a sphere: cup, plate, bowl)
    turns by exactly the robot's bearing; any other (boxes) by the quarter turn of its own
    frame nearest to it, so that "front" is the face the robot sees. The names say where
    the gripper holds the object as the robot sees it, as CRAM's grasps do:
      front        on the side facing the robot,
      left_side    on the robot's left of the object,
      right_side   on the robot's right of the object,
      top          from above.
    The pre-grasp is the grasp moved back along the approach (the tool frame's -x) by
    PreGraspOffset metres.

    Quaternions are x, y, z, w (ROS order); s = sin(pi/4) = 0.7071067811865476.
*/

:- multifile grasp/4, robot_arm/4, robot_camera/3.

%!  grasp(?Type, ?Name, ?GraspPose, ?PreGraspOffset) is nondet.
%
%   Objects of Type can be held with the grasp Name: the tool frame at GraspPose in the
%   object's grasp frame, approached from PreGraspOffset metres back along the tool x.

%   Cup (cylinder r 0.04, h 0.10): fingers horizontal around the middle of the body.
%   front: approach along +x (tool = grasp frame); left_side: approach along -y (a turn
%   of -pi/2 about z); right_side: approach along +y (+pi/2 about z).
grasp(cup, front,      pose([0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 1.0]), 0.1).
grasp(cup, left_side,  pose([0.0, 0.0, 0.0], [0.0, 0.0, -0.7071067811865476, 0.7071067811865476]), 0.1).
grasp(cup, right_side, pose([0.0, 0.0, 0.0], [0.0, 0.0, 0.7071067811865476, 0.7071067811865476]), 0.1).

%   Plate (cylinder r 0.12, h 0.02): from the side at its rim, the pads 2 cm in from the
%   edge, the fingers closing vertically on the rim (tool y = +z). front: tool x = +x
%   (a turn of pi/2 about x); left_side: tool x = -y, y = +z (Rz(-pi/2) Rx(pi/2));
%   right_side: tool x = +y, y = +z (Rz(pi/2) Rx(pi/2)).
grasp(plate, front,      pose([-0.10, 0.0, 0.0], [0.7071067811865476, 0.0, 0.0, 0.7071067811865476]), 0.1).
grasp(plate, left_side,  pose([0.0, 0.10, 0.0], [0.5, -0.5, -0.5, 0.5]), 0.1).
grasp(plate, right_side, pose([0.0, -0.10, 0.0], [0.5, 0.5, 0.5, 0.5]), 0.1).

%   Bowl (cylinder r 0.07, h 0.065, wider than the gripper opens): from above, the pads
%   across the wall 2 cm below the rim (z = 0.0325 - 0.02). top: on the rim facing the
%   robot, tool x = -z, fingers closing along x (Ry(pi/2) Rx(pi/2)); left_side and
%   right_side: on the rims to the robot's left and right, tool x = -z, fingers closing
%   along y (Ry(pi/2)).
grasp(bowl, top,        pose([-0.06, 0.0, 0.0125], [0.5, 0.5, -0.5, 0.5]), 0.1).
grasp(bowl, left_side,  pose([0.0, 0.06, 0.0125], [0.0, 0.7071067811865476, 0.0, 0.7071067811865476]), 0.1).
grasp(bowl, right_side, pose([0.0, -0.06, 0.0125], [0.0, 0.7071067811865476, 0.0, 0.7071067811865476]), 0.1).

%   Boxes (milk 0.07 x 0.07 x 0.20, cereal 0.06 x 0.19 x 0.29): horizontal fingers
%   around the middle, like the cup.
grasp(milk, front,        pose([0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 1.0]), 0.1).
grasp(milk, left_side,    pose([0.0, 0.0, 0.0], [0.0, 0.0, -0.7071067811865476, 0.7071067811865476]), 0.1).
grasp(milk, right_side,   pose([0.0, 0.0, 0.0], [0.0, 0.0, 0.7071067811865476, 0.7071067811865476]), 0.1).
grasp(cereal, front,      pose([0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 1.0]), 0.1).
grasp(cereal, left_side,  pose([0.0, 0.0, 0.0], [0.0, 0.0, -0.7071067811865476, 0.7071067811865476]), 0.1).
grasp(cereal, right_side, pose([0.0, 0.0, 0.0], [0.0, 0.0, 0.7071067811865476, 0.7071067811865476]), 0.1).

%!  robot_arm(?Robot, ?Arm, ?BaseLink, ?ToolFrame) is nondet.
%
%   Robot (a model name) has an arm called Arm, the kinematic chain from BaseLink to
%   ToolFrame. Without a clause for a model, the reaching predicates use the PR2's two
%   arms below.

robot_arm(pr2, left,  torso_lift_link, l_gripper_tool_frame).
robot_arm(pr2, right, torso_lift_link, r_gripper_tool_frame).

%!  robot_camera(?Robot, ?BaseLink, ?OpticalFrame) is nondet.
%
%   Robot's head is the chain from BaseLink to the camera's OpticalFrame (z along the
%   view): for the PR2, head_pan_joint and head_tilt_joint. Without a clause, the PR2's.

robot_camera(pr2, torso_lift_link, wide_stereo_optical_frame).

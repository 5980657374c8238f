% The reaching predicates (predicates.md sections 3 and 4) over the natives
% of builtins/src/reaching/predicates.rs, which read the KB's grasp/4,
% robot_arm/4, robot_camera/3 and camera_link/2 facts (kb/grasps.pl) as
% every KB fact is read (builtins/src/kb.rs). Without robot_arm/4 facts for
% a robot, the PR2's arms are used; without grasp/4 facts for a type,
% grasps derived from the object's shape. Loaded after world.pl, as
% library predicates.

% For the process modules (prelude/process_modules.pl): Obj's grasps as
% [g(Name, GraspPose, PreGraspOffset), ...], the KB's for its type or
% derived from its shape; the type argument is the caller's, unused.
% '$reach_arms'/2 and '$reach_camera'/2 are natives beside it.
'$reach_grasps'(_, Gs, O, Pred) :- '$reach_grasps'(O, Gs, Pred).

'$reachable'(W, R, O, Pred) :-
    '$reach_objects'(W, R, O, Os, Pred),
    '$world_member'(O-_, Os),
    '$reachable'(W, R, O, _, true, [_|_], Pred).

'$reachable_arm'(W, R, O, A, Pred) :-
    '$reach_objects'(W, R, O, Os, Pred),
    '$world_member'(O-_, Os),
    '$reachable'(W, R, O, A, false, As, Pred),
    '$world_member'(A, As).

%% reachable(?W, +Robot, ?Obj)
% Some grasp of Obj's type (its grasp/4 facts, else grasps derived from
% Obj's shape, said once per type) has an inverse-kinematics solution
% for one of Robot's arms from where Robot stands, the gripper within 1 cm
% and 0.1 rad of the grasp pose. Enumerates objects when Obj is unbound.
reachable(W, R, O) :- '$reachable'(W, R, O, reachable/3).

%% reachable(+Robot, ?Obj)
% reachable/3 in the current world.
reachable(R, O) :- '$reachable'(_, R, O, reachable/2).

%% reachable_arm(?W, +Robot, ?Obj, ?Arm)
% As reachable/3, naming the arm; enumerates the arms that reach.
reachable_arm(W, R, O, A) :- '$reachable_arm'(W, R, O, A, reachable_arm/4).

%% reachable_arm(+Robot, ?Obj, ?Arm)
% reachable_arm/4 in the current world.
reachable_arm(R, O, A) :- '$reachable_arm'(_, R, O, A, reachable_arm/3).

'$blocking'(W, R, O, Bs, Pred) :-
    '$reach_objects'(W, R, O, Os, Pred),
    '$world_member'(O-_, Os),
    '$blockers'(W, R, O, L, Pred),
    sort(L, Bs).

%% blocking(?W, +Robot, ?Obj, -Blockers)
% Blockers is the sorted list of objects and links that Robot's links
% collide with in its reaching configurations for Obj (each arm and grasp
% with an IK solution: the grasp and the pre-grasp), leaving out Obj and
% what Obj stands on. Fails when Obj is not reachable.
blocking(W, R, O, Bs) :- '$blocking'(W, R, O, Bs, blocking/4).

%% blocking(+Robot, ?Obj, -Blockers)
% blocking/4 in the current world.
blocking(R, O, Bs) :- '$blocking'(_, R, O, Bs, blocking/3).

%% look_at(+Robot, +Target)
% Pan and tilt Robot's head so that its camera's optical axis (the frame
% visible/2 sees from) passes through Target (a pose, or an object: the
% centre of its box). Undone on backtracking, as assert_joint_state/3;
% fails where the joint limits forbid it.
look_at(R, T) :- '$look_at'(R, T, look_at/2).

'$reach_sampled'(R, O, Pred) :-
    (   var(O)
    ->  throw(error(instantiation_error, Pred))
    ;   true
    ),
    '$reach_objects'(_, R, O, [_], Pred).

%% poses_for_reaching(+Robot, +Obj, -BasePose)
% BasePose is a pose for Robot's base, sampled around Obj (0.2 to 0.7 m
% beyond the front of the base, facing it), from which the base is free
% and Obj is reachable. Lazy and seeded (set_random/1); gives up after
% max_location_samples candidates or 30 rejections in a row.
poses_for_reaching(R, O, P) :-
    '$reach_sampled'(R, O, poses_for_reaching/3),
    '$poses_for_reaching'(R, O, P).

%% poses_for_seeing(+Robot, +Obj, -BasePose)
% As poses_for_reaching/3, 0.3 to 1.5 m beyond the base front, each
% validated by pointing the head at Obj (look_at/2) and visible/3 from
% there.
poses_for_seeing(R, O, P) :-
    '$reach_sampled'(R, O, poses_for_seeing/3),
    '$poses_for_seeing'(R, O, P).

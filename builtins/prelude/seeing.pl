% The seeing part of the world library: visible/2,3, visibility/3,4 and
% occluding/3,4 of predicates.md section 3, over the list-returning natives
% of builtins/src/seeing/predicates.rs (the last argument is the public
% predicate's arity, so that errors name the predicate that was called).
% Camera: a pose (the optical frame), a robot (its camera link) or
% link(Model, Link). W unbound: the current world.

% A robot's camera is the link of the KB's camera_link(Robot, Link) fact,
% else the optical frame of its robot_camera(Robot, BaseLink, OpticalFrame)
% fact: the same frame look_at/2 points. These belong to the KB (they are
% not declared here, so that they stay out of a user's listing/0 and
% current_predicate/1). Without a fact, a robot's camera is the first of
% wide_stereo_optical_frame, head_mount_kinect_rgb_optical_frame,
% narrow_stereo_optical_frame it has, else a link named *_optical_frame.

%% visible(?W, +Camera, ?O)
% O's visibility fraction from Camera is at least visibility_threshold
% (0.9). With O unbound, enumerates the visible objects and links.
visible(W, C, O) :- '$visible'(W, C, O, L, 3), '$world_member'(O, L).

%% visible(+Camera, ?O)
% visible/3 in the current world.
visible(C, O) :- '$visible'(_, C, O, L, 2), '$world_member'(O, L).

%% visibility(?W, +Camera, ?O, -Fraction)
% O's pixels in the full render from Camera over O's pixels in a render of
% O alone with the camera turned to look at it (CRAM's three renders).
% With O unbound, enumerates the objects and links with a pixel in view.
visibility(W, C, O, F) :- '$visibility'(W, C, O, L, 4), '$world_member'(O-F, L).

%% visibility(+Camera, ?O, -Fraction)
% visibility/4 in the current world.
visibility(C, O, F) :- '$visibility'(_, C, O, L, 3), '$world_member'(O-F, L).

%% occluding(?W, +Camera, ?O, ?Occluder)
% Occluder is in front of O: it covers pixels of O's render alone from
% Camera. Enumerates each occluder once, sorted; with O unbound, every
% object and link with its occluders.
occluding(W, C, O, X) :- '$occluding'(W, C, O, X, L, 4), '$world_member'(O-X, L).

%% occluding(+Camera, ?O, ?Occluder)
% occluding/4 in the current world.
occluding(C, O, X) :- '$occluding'(_, C, O, X, L, 3), '$world_member'(O-X, L).

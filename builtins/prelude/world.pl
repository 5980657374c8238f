% The world library's Prolog part: the nondeterministic relations of
% predicates.md written over deterministic '$name' natives that return
% lists (builtins/src/predicates.rs). Loaded after the interpreter's
% prelude, as library predicates.

% member/2 as SWI writes it: indexing on the tail leaves no choicepoint
% after the last element, so a relation with one answer is deterministic.
'$world_member'(X, [Y|T]) :- '$world_member_'(T, X, Y).
'$world_member_'(_, X, X).
'$world_member_'([Y|T], X, _) :- '$world_member_'(T, X, Y).

%% object(?Obj)
% Obj is a spawned object or a loaded model of the current world.
object(O) :- '$objects'(L), '$world_member'(O, L).

%% object_type(?Obj, ?Type)
% Type is the type Obj was spawned with (`model` for a URDF model).
object_type(O, T) :- '$object_types'(O, L), '$world_member'(O-T, L).

%% joint_state(+Model, ?Joint, ?Value)
% Value is the position of Model's non-fixed Joint (radians or metres).
joint_state(M, J, V) :- '$joint_states'(M, J, L), '$world_member'(J-V, L).

%% contact(?W, ?O1, ?O2)
% O1 and O2 touch or overlap (distance at most contact_tolerance, 1 mm).
% With unbound arguments it enumerates, each pair in both orders.
contact(W, A, B) :- '$contacts'(W, A, B, Ps), '$world_member'(A-B, Ps).

%% contact(?O1, ?O2)
% contact/3 in the current world.
contact(A, B) :- contact(_, A, B).

%% stable(?W, ?Obj)
% Simulating a copy of W for stable_time (0.5 s) moves Obj less than 5 mm
% and 0.15 rad (CRAM). The world itself never changes. An upright box,
% cylinder or sphere resting on one fixed horizontal face, its centre of
% mass well inside it and nothing else near, is stable without simulating;
% a thing with nothing within 2 cm under it is not. Ctrl-C stops the run.
stable(W, O) :- '$stable'(W, O, L), '$world_member'(O, L).

%% stable(?Obj)
% stable/2 in the current world.
stable(O) :- stable(_, O).

%% supported_by(?W, ?Obj, ?Support)
% Obj is in contact with Support and its bounding-box centre is above
% Support's (CRAM's supported-by).
supported_by(W, O, S) :- contact(W, O, S), '$above'(W, O, S).

%% supported_by(?Obj, ?Support)
% supported_by/3 in the current world.
supported_by(O, S) :- supported_by(_, O, S).

%% on(?Obj, ?Support)
% The ICRA paper's On: Obj is supported by Support in the current world.
on(O, S) :- supported_by(_, O, S).

%% with_world(+W, :Goal)
% Run Goal with W as the current world; the previous world is current
% again when Goal exits, fails or raises (the switch is trailed).
with_world(W, G) :-
    current_world(Old),
    '$set_current_world'(W),
    call(G),
    '$set_current_world'(Old).

%% physics_flag(?Name, ?Value)
% The physics flags (section 7): stable_time, visibility_threshold,
% camera, renderer, max_location_samples, contact_tolerance.
physics_flag(N, V) :- '$physics_flags'(N, L), '$world_member'(N-V, L).

% The plans (achieve/1, perceive/1, at_location/2) projected on the paper's
% scene (kb/scenario.pl): the task tree they record (goals, parents,
% statuses, times), the events of Table I their process modules emit, and a
% failure and an error inside a plan recorded, not lost.
:- consult('../../kb/scenario.pl').
% The CPU ray caster, exact on every machine (predicates.md, rendering).
:- set_physics_flag(renderer, cpu).

r(X, R) :- R is round(X * 1000) / 1000.

%   tasks(+TL, -Tasks): each task as Goal-Status-Parent (the parent's goal, or none),
%   in the order they started; long location designators shown by their functor.
tasks(TL, Ts) :-
    findall(S-(G-St-P), ( task(T, TL), task_goal(T, G0, TL), short(G0, G),
                          task_status(T, St, TL), task_start(T, S, TL),
                          ( subtask(Pa, T, TL), task_goal(Pa, PG0, TL) -> short(PG0, P) ; P = none ) ),
            L),
    keysort(L, L1),
    findall(X, member(_-X, L1), Ts).

short(at_location(a(location, Ps)), at_location(Tos)) :- !, findall(to(X), member(to(X), Ps), Tos).
short(achieve(object_placed_at(O, _)), achieve(object_placed_at(O, '...'))) :- !.
short(achieve(loc(O, _)), achieve(loc(O, '...'))) :- !.
short(top_level(_), top_level) :- !.
short(G, G).

%   events(+TL, -Events): the events with their times rounded, action designators left out.
events(TL, Es) :-
    timeline_events(TL, L),
    findall(T-E, ( member(T0-E0, L), r(T0, T), event(E0, E) ), Es).

event(action_started(M, _), started(M)) :- !.
event(action_finished(M, _), finished(M)) :- !.
event(E, E).

%   A cup out of every reach, floating above the middle of the room.
:- spawn_object(kite, cup, pose([0.0, 0.0, 2.4], [0.0, 0.0, 0.0, 1.0])).

%   show(+List): one element a line, in full.
show(L) :- forall(member(X, L), (writeq(X), nl)).

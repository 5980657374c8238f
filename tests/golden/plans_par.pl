% The paper's example of concurrent actions (section V.B): the robot puts
% the cup down in front of the plate while, in a par/1 branch of its own,
% it looks for the plate. Which happens first in projection time decides
% whether the perception sees the plate: with the default perception time
% (1 s) it ends long before the put-down (7 s) and succeeds; with 12 s it
% ends after the cup is down in front of the plate, fails (recorded on the
% task tree), and the plan goes on to the next place to stand.
:- consult('../../kb/scenario.pl').
% The CPU ray caster, exact on every machine (predicates.md, rendering).
:- set_physics_flag(renderer, cpu).
:- dynamic(projection_setting/2).

demo :-
    achieve(object_in_hand(cup)),
    cup_in_front_of_plate(L),
    resolve(a(location, [to(reach), to(see), obj(cup), location(L)]), B),
    perform(an(action, [type(navigation), goal(B)])),
    par([ perform(an(action, [to(put_down), obj(cup), at(L)])),
          perceive(plate) ]).

r(X, R) :- R is round(X * 1000) / 1000.

%   changes(+TL): the events that are not action_started/finished, times rounded.
changes(TL) :-
    timeline_events(TL, Es),
    forall(( member(T-E, Es), E \= action_started(_, _), E \= action_finished(_, _) ),
           ( r(T, T1), writeq(T1-E), nl )).

%   perceptions(+TL, -Ps): the perceive tasks' goals, statuses and end times.
perceptions(TL, Ps) :-
    findall(G-S-E, ( task(K, TL), task_goal(K, G, TL), G = perceive(_),
                     task_status(K, S, TL), task_end(K, E0, TL), r(E0, E) ), Ps).

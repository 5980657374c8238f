% Seeing in the ICRA kitchen (kb/kitchen.pl) with the CPU renderer, whose
% pixel counts are the same on every machine.
:- consult('../../kb/kitchen.pl').
:- set_physics_flag(renderer, cpu).

% An optical frame 0.72 m in front of the cup (y 1.62), level, looking
% along +y (z forward, x right = world +x, y down = world -z).
front(pose([-1.2, 0.9, 0.98], [-0.7071067811865476, 0, 0, 0.7071067811865476])).

% The same camera moved along world x by DX, along y by DY.
moved(DX, DY, pose([X, Y, 0.98], Q)) :-
    front(pose([X0, Y0, _], Q)), X is X0 + DX, Y is Y0 + DY.

% A flat board kept out of the way until a query puts it between the
% camera and the cup.
:- spawn(board, board, box(0.3, 0.02, 0.3), pose([3, 3, 0.15], [0, 0, 0, 1]), [static(true)]).
between(pose([-1.2, 1.25, 0.98], [0, 0, 0, 1])).

r(F, R) :- R is round(F * 1000) / 1000.

% The PNG's width and height, from its IHDR chunk (bytes 17..24).
png_size(File, W, H) :-
    open(File, read, S, [type(binary)]),
    findall(B, (between(1, 24, _), get_byte(S, B)), Bs),
    close(S),
    length(Pre, 16), append(Pre, [W1, W2, W3, W4, H1, H2, H3, H4], Bs),
    W is W1 << 24 + W2 << 16 + W3 << 8 + W4,
    H is H1 << 24 + H2 << 16 + H3 << 8 + H4.

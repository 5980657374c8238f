% The forms without a world argument (predicates.md: every geometric
% predicate has one, in the current world), render_png/2 and
% render_ids_png/2 among them, and the camera flag's limits.
:- consult('../../kb/kitchen.pl').
:- set_physics_flag(renderer, cpu).

% The PNG's width and height, from its IHDR chunk (bytes 17..24).
png_size(File, W, H) :-
    open(File, read, S, [type(binary)]),
    findall(B, (between(1, 24, _), get_byte(S, B)), Bs),
    close(S),
    length(Pre, 16), append(Pre, [W1, W2, W3, W4, H1, H2, H3, H4], Bs),
    W is W1 << 24 + W2 << 16 + W3 << 8 + W4,
    H is H1 << 24 + H2 << 16 + H3 << 8 + H4.

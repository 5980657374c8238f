% The exports of a timeline: JSON (printed back here), the SVG picture
% (its first line), a picture of the stored world at an event time through
% holds/3, and the errors of bad arguments.
:- set_physics_flag(renderer, cpu).
:- spawn(table, table, box(1.0, 0.8, 0.05), pose([0, 0, 0.725], [0, 0, 0, 1]), [static(true)]).
:- spawn(cup, cup, cylinder(0.04, 0.1), pose([0, 0, 0.8], [0, 0, 0, 1])).

plan :-
    with_task(slide(cup),
      ( with_task(move(cup, 0.2),
          ( assert_pose(cup, pose([0.2, 0, 0.8], [0, 0, 0, 1])),
            '$emit_event'(object_moved(cup, 'to the right')),
            '$record_designator'(a(location, [on(table)]), pose([0.2, 0, 0.8], [0, 0, 0, 1])),
            '$advance_clock'(2) )),
        with_task(check, fail) ; true )).

cat(F) :-
    open(F, read, S),
    get_char(S, C),
    cat_(C, S),
    close(S).
cat_(end_of_file, _) :- !.
cat_(C, S) :- put_char(C), get_char(S, D), cat_(D, S).

first_line(F, L) :-
    open(F, read, S),
    read_line(S, Cs),
    close(S),
    atom_chars(L, Cs).
read_line(S, Cs) :-
    get_char(S, C),
    (   (C == '\n' ; C == end_of_file)
    ->  Cs = []
    ;   Cs = [C|T], read_line(S, T)
    ).

png_size(F, W, H) :-
    open(F, read, S, [type(binary)]),
    length(Skip, 16), maplist(get_byte(S), Skip),
    length(WB, 4), maplist(get_byte(S), WB),
    length(HB, 4), maplist(get_byte(S), HB),
    close(S),
    foldl([B, A0, A]>>(A is A0 * 256 + B), WB, 0, W),
    foldl([B, A0, A]>>(A is A0 * 256 + B), HB, 0, H).

% A line of a text file that contains Sub.
line_with(F, Sub, L) :-
    open(F, read, S),
    lines(S, Ls),
    close(S),
    member(L, Ls),
    sub_atom(L, _, _, _, Sub),
    !.
lines(S, Ls) :-
    read_line(S, Cs),
    (   Cs == [], peek_char(S, end_of_file)
    ->  Ls = []
    ;   atom_chars(L, Cs), Ls = [L|T], lines(S, T)
    ).

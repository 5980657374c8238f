%% SWI-Prolog's library(option): reading Name(Value) option lists, the way
%% SWI's own predicates take their options.
%
%  An option is Name(Value) or Name = Value; the first matching one wins.

%% option(?Option, +Options)
%  Option (Name(Value)) is in Options; the first one of that name counts.
option(Opt, Options) :-
    '$option_name'(Opt, Name, Value),
    '$option_find'(Options, Name, V),
    !,
    Value = V.

%% option(?Option, +Options, +Default)
%  As option/2, Value being Default when Options has no such option.
option(Opt, Options, Default) :-
    '$option_name'(Opt, Name, Value),
    (   '$option_find'(Options, Name, V)
    ->  Value = V
    ;   Value = Default
    ).

%% select_option(?Option, +Options, -Rest)
%  As option/2, Rest being Options without that option.
select_option(Opt, Options, Rest) :-
    '$option_name'(Opt, Name, Value),
    '$option_select'(Options, Name, V, Rest),
    !,
    Value = V.

%% select_option(?Option, +Options, -Rest, +Default)
%  As select_option/3, Value being Default when there is no such option.
select_option(Opt, Options, Rest, Default) :-
    '$option_name'(Opt, Name, Value),
    (   '$option_select'(Options, Name, V, Rest0)
    ->  Value = V,
        Rest = Rest0
    ;   Value = Default,
        Rest = Options
    ).

%% merge_options(+New, +Old, -Merged)
%  New's options, and those of Old whose name New does not have; sorted.
merge_options(New, Old, Merged) :-
    '$option_canonical'(New, NewC),
    '$option_canonical'(Old, OldC),
    findall(O, ( member(O, OldC), functor(O, N, 1), \+ ( member(P, NewC), functor(P, N, 1) ) ), Keep),
    append(NewC, Keep, All),
    sort(All, Merged).

'$option_name'(Opt, Name, Value) :-
    (   var(Opt)
    ->  throw(error(instantiation_error, option/2))
    ;   Opt = (Name = Value)
    ->  true
    ;   compound(Opt), functor(Opt, Name, 1)
    ->  arg(1, Opt, Value)
    ;   throw(error(type_error(option, Opt), option/2))
    ).

'$option_find'(Options, Name, V) :-
    must_be(list, Options),
    member(O, Options),
    (   O = (Name = V0)
    ->  true
    ;   compound(O), functor(O, Name, 1), arg(1, O, V0)
    ),
    !,
    V = V0.

'$option_select'([O|Os], Name, V, Rest) :-
    (   (   O = (Name = V0)
        ->  true
        ;   compound(O), functor(O, Name, 1), arg(1, O, V0)
        )
    ->  V = V0,
        Rest = Os
    ;   Rest = [O|Rest1],
        '$option_select'(Os, Name, V, Rest1)
    ).

'$option_canonical'([], []).
'$option_canonical'([O|Os], [C|Cs]) :-
    (   O = (N = V)
    ->  C =.. [N, V]
    ;   C = O
    ),
    '$option_canonical'(Os, Cs).

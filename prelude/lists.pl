%% List manipulation: SWI-Prolog's library(lists), library(pairs) and
%% library(ordsets), with their semantics and determinism.
%
%  Written the way SWI-Prolog's library is (BSD-2, Wielemaker & O'Keefe):
%  the list is the first argument of every loop so that first-argument
%  indexing leaves no choicepoint on the last element, and the recursive
%  call is the last call of its clause (outside if-then-else branches, where
%  the engine cannot reuse the frame) so that loops run in constant frames.
%
%  envision has a single module and library predicates cannot be redefined,
%  so every helper is named '$lists_...' (or '$ord_...') to leave ordinary
%  names such as perm/2 or flatten/3 free for programs.
%
%  Errors are ISO error terms whose context is the library predicate the
%  program called (error(type_error(integer, a), numlist/3)); SWI leaves the
%  context unbound for errors raised through must_be/2. Predicates that SWI
%  writes as single-sided-unification rules (=>) raise SWI's
%  existence_error(matching_rule, lists:Goal) when no rule matches, e.g.
%  sum_list/2 on a partial list, instead of binding the list.

%  ------------------------------------------------------------ helpers

%% '$lists_must_be'(+Type, @Term, +PI)
%  As SWI's must_be/2 for the types this library checks, raising the error
%  with context PI.
'$lists_must_be'(integer, X, PI) :-
    (   integer(X) -> true
    ;   var(X) -> throw(error(instantiation_error, PI))
    ;   throw(error(type_error(integer, X), PI))
    ).
'$lists_must_be'(nonneg, X, PI) :-
    (   integer(X), X >= 0 -> true
    ;   var(X) -> throw(error(instantiation_error, PI))
    ;   throw(error(type_error(nonneg, X), PI))
    ).
'$lists_must_be'(positive_integer, X, PI) :-
    (   integer(X), X >= 1 -> true
    ;   var(X) -> throw(error(instantiation_error, PI))
    ;   throw(error(type_error(positive_integer, X), PI))
    ).
'$lists_must_be'(list, X, PI) :-
    (   is_list(X) -> true
    ;   '$lists_skip'(X, 0, _, T), var(T) -> throw(error(instantiation_error, PI))
    ;   throw(error(type_error(list, X), PI))
    ).

%% '$lists_no_rule'(+Goal, +PI)
%  No rule of an SSU (=>) predicate matches Goal: SWI-Prolog's error.
'$lists_no_rule'(Goal, PI) :-
    throw(error(existence_error(matching_rule, Goal), PI)).

%% '$lists_skip'(@List, +Len0, -Len, -Tail)
%  Tail is what follows the longest list prefix of List, Len0 plus the
%  length of that prefix is Len (SWI's '$skip_list'/3). A cyclic term has
%  the tail '$cyclic' (so that callers raise a type error rather than
%  loop).
'$lists_skip'(L, N0, N, T) :-
    (   cyclic_term(L)
    ->  N = N0,
        T = '$cyclic'
    ;   '$lists_skip_'(L, N0, N, T)
    ).

'$lists_skip_'(L, N0, N, T) :- var(L), !, N = N0, T = L.
'$lists_skip_'([_|L], N0, N, T) :- !, N1 is N0+1, '$lists_skip_'(L, N1, N, T).
'$lists_skip_'(T, N, N, T).

%  ------------------------------------------------------------ basics

%% append(?List1, ?List2, ?List1AndList2)
%  List1AndList2 is the concatenation of List1 and List2.
append([], L, L).
append([H|T], L, [H|R]) :-
    append(T, L, R).

%% '$append'(?List1, ?List2, ?List1AndList2)
%  append/3 under SWI's system name, as DCG translation emits it for a
%  terminal list with an open tail.
'$append'([], L, L).
'$append'([H|T], L, [H|R]) :-
    '$append'(T, L, R).

%% append(+ListOfLists, ?List)
%  List is the concatenation of the lists in ListOfLists.
append(ListOfLists, List) :-
    '$lists_must_be'(list, ListOfLists, append/2),
    '$lists_append_'(ListOfLists, List).

'$lists_append_'([], []).
'$lists_append_'([L|Ls], As) :-
    append(L, Ws, As),
    '$lists_append_'(Ls, Ws).

%% member(?Elem, ?List)
%  Elem is an element of List. Deterministic on the last element.
member(El, [H|T]) :-
    '$lists_member_'(T, El, H).

'$lists_member_'(_, El, El).
'$lists_member_'([H|T], El, _) :-
    '$lists_member_'(T, El, H).

%% memberchk(?Elem, +List)
%  The first element of List that unifies with Elem, deterministically.
memberchk(El, L) :-
    member(El, L),
    !.

%% prefix(?Part, ?Whole)
%  Part is a leading part of Whole.
prefix([], _).
prefix([E|T0], [E|T]) :-
    prefix(T0, T).

%% select(?Elem, ?List1, ?List2)
%  List2 is List1 without one occurrence of Elem.
select(X, [Head|Tail], Rest) :-
    '$lists_select3_'(Tail, Head, X, Rest).

'$lists_select3_'(Tail, Head, Head, Tail).
'$lists_select3_'([Head2|Tail], Head, X, [Head|Rest]) :-
    '$lists_select3_'(Tail, Head2, X, Rest).

%% selectchk(+Elem, +List, -Rest)
%  select/3, deterministically: removes the first occurrence.
selectchk(Elem, List, Rest) :-
    select(Elem, List, Rest0),
    !,
    Rest = Rest0.

%% select(?X, ?XList, ?Y, ?YList)
%  YList is XList with one occurrence of X replaced by Y.
select(X, XList, Y, YList) :-
    '$lists_select4_'(XList, X, Y, YList).

'$lists_select4_'([X|List], X, Y, [Y|List]).
'$lists_select4_'([X0|XList], X, Y, [X0|YList]) :-
    '$lists_select4_'(XList, X, Y, YList).

%% selectchk(?X, ?XList, ?Y, ?YList)
%  select/4, deterministically.
selectchk(X, XList, Y, YList) :-
    select(X, XList, Y, YList),
    !.

%% nextto(?X, ?Y, ?List)
%  Y directly follows X in List.
nextto(X, Y, [X,Y|_]).
nextto(X, Y, [_|Zs]) :-
    nextto(X, Y, Zs).

%% delete(+List, @Elem, -Rest)
%  Rest is List without the elements that unify with Elem (without
%  binding them).
delete([], _, []).
delete([Elem|Tail], Del, Result) :-
    (   \+ Elem \= Del
    ->  Result = Rest
    ;   Result = [Elem|Rest]
    ),
    delete(Tail, Del, Rest).

%% nth0(?Index, ?List, ?Elem)
%  Elem is the Index-th element of List, counting from 0.
nth0(Index, List, Elem) :-
    (   integer(Index)
    ->  Index >= 0,
        '$lists_nth_det'(Index, List, Elem)
    ;   var(Index)
    ->  List = [H|T],
        '$lists_nth_gen'(T, Elem, H, 0, Index)
    ;   '$lists_must_be'(integer, Index, nth0/3)
    ).

%% nth1(?Index, ?List, ?Elem)
%  Elem is the Index-th element of List, counting from 1.
nth1(Index, List, Elem) :-
    (   integer(Index)
    ->  Index0 is Index - 1,
        Index0 >= 0,
        '$lists_nth_det'(Index0, List, Elem)
    ;   var(Index)
    ->  List = [H|T],
        '$lists_nth_gen'(T, Elem, H, 1, Index)
    ;   '$lists_must_be'(integer, Index, nth1/3)
    ).

'$lists_nth_det'(0, [Elem|_], Elem) :- !.
'$lists_nth_det'(N, [_|Tail], Elem) :-
    M is N - 1,
    '$lists_nth_det'(M, Tail, Elem).

'$lists_nth_gen'(_, Elem, Elem, Base, Base).
'$lists_nth_gen'([H|Tail], Elem, _, N, Base) :-
    M is N + 1,
    '$lists_nth_gen'(Tail, Elem, H, M, Base).

%% nth0(?Index, ?List, ?Elem, ?Rest)
%  As nth0/3; Rest is List without Elem.
nth0(V, In, Element, Rest) :-
    var(V),
    !,
    '$lists_generate_nth'(0, V, In, Element, Rest).
nth0(V, In, Element, Rest) :-
    '$lists_must_be'(nonneg, V, nth0/4),
    '$lists_find_nth0'(V, In, Element, Rest).

%% nth1(?Index, ?List, ?Elem, ?Rest)
%  As nth1/3; Rest is List without Elem.
nth1(V, In, Element, Rest) :-
    var(V),
    !,
    '$lists_generate_nth'(1, V, In, Element, Rest).
nth1(V, In, Element, Rest) :-
    '$lists_must_be'(positive_integer, V, nth1/4),
    V0 is V - 1,
    '$lists_find_nth0'(V0, In, Element, Rest).

'$lists_generate_nth'(I, I, [Head|Rest], Head, Rest).
'$lists_generate_nth'(I, IN, [H|List], El, [H|Rest]) :-
    I1 is I + 1,
    '$lists_generate_nth'(I1, IN, List, El, Rest).

'$lists_find_nth0'(0, [Head|Rest], Head, Rest) :- !.
'$lists_find_nth0'(N, [Head|Rest0], Elem, [Head|Rest]) :-
    M is N - 1,
    '$lists_find_nth0'(M, Rest0, Elem, Rest).

%% last(?List, ?Last)
%  Last is the last element of List.
last([X|Xs], Last) :-
    '$lists_last_'(Xs, X, Last).

'$lists_last_'([], Last, Last).
'$lists_last_'([X|Xs], _, Last) :-
    '$lists_last_'(Xs, X, Last).

%% proper_length(@List, -Length)
%  List is a proper list of Length elements; fails on partial lists.
proper_length(List, Length) :-
    is_list(List),
    length(List, Length).

%% same_length(?List1, ?List2)
%  The lists have the same number of elements.
same_length(L1, L2) :-
    '$lists_same_length_as'(L1, L2),
    '$lists_same_length'(L1, L2).

'$lists_same_length'([], []).
'$lists_same_length'([_|T1], [_|T2]) :-
    '$lists_same_length'(T1, T2).

% '$lists_same_length_as'(?L1, +L2): an unbound L1 gets the length of the
% proper list L2, so that a loop indexed on L1 is deterministic as in
% SWI-Prolog (whose just-in-time indexing uses L2 instead).
'$lists_same_length_as'(L1, L2) :-
    (   var(L1),
        is_list(L2)
    ->  length(L2, N),
        length(L1, N)
    ;   true
    ).

%% reverse(?List1, ?List2)
%  List2 has the elements of List1 in reverse order.
reverse(Xs, Ys) :-
    '$lists_same_length_as'(Xs, Ys),
    '$lists_reverse'(Xs, Ys, [], Ys).

'$lists_reverse'([], [], Ys, Ys).
'$lists_reverse'([X|Xs], [_|Bound], Rs, Ys) :-
    '$lists_reverse'(Xs, Bound, [X|Rs], Ys).

%% permutation(?List1, ?List2)
%  List2 is a permutation of List1 (one of the two must be a list or
%  both partial lists).
permutation(Xs, Ys) :-
    '$lists_skip'(Xs, 0, Xlen, XTail),
    '$lists_skip'(Ys, 0, Ylen, YTail),
    (   XTail == [], YTail == []
    ->  Xlen == Ylen
    ;   var(XTail), YTail == []
    ->  length(Xs, Ylen)
    ;   XTail == [], var(YTail)
    ->  length(Ys, Xlen)
    ;   var(XTail), var(YTail)
    ->  length(Xs, Len),
        length(Ys, Len)
    ;   '$lists_must_be'(list, Xs, permutation/2),
        '$lists_must_be'(list, Ys, permutation/2)
    ),
    '$lists_perm'(Xs, Ys).

'$lists_perm'([], []).
'$lists_perm'(List, [First|Perm]) :-
    select(First, List, Rest),
    '$lists_perm'(Rest, Perm).

%% flatten(+NestedList, -FlatList)
%  FlatList has the non-list elements of NestedList and its sublists, in
%  order; a variable counts as an element.
flatten(List, FlatList) :-
    '$lists_flatten'(List, [], FlatList0),
    !,
    FlatList = FlatList0.

'$lists_flatten'(Var, Tl, [Var|Tl]) :-
    var(Var),
    !.
'$lists_flatten'([], Tl, Tl) :- !.
'$lists_flatten'([Hd|Tl], Tail, List) :-
    !,
    '$lists_flatten'(Hd, FlatHeadTail, List),
    '$lists_flatten'(Tl, Tail, FlatHeadTail).
'$lists_flatten'(NonList, Tl, [NonList|Tl]).

%% clumped(+Items, -Pairs)
%  Pairs is Item-Count for each run of equal (==) adjacent items.
clumped(Items, Counts) :-
    '$lists_clump'(Items, Counts).

'$lists_clump'([], []).
'$lists_clump'([H|T0], [H-C|T]) :-
    '$lists_ccount'(T0, H, T1, 1, C),
    '$lists_clump'(T1, T).

'$lists_ccount'([H|T0], E, T, C0, C) :-
    E == H,
    !,
    C1 is C0 + 1,
    '$lists_ccount'(T0, E, T, C1, C).
'$lists_ccount'(List, _, List, C, C).

%  ------------------------------------------------------------ ordering

%% max_member(-Max, +List)
%  Max is the largest element of List in the standard order of terms;
%  fails on the empty list.
max_member(Max, List) :-
    (   List == []
    ->  fail
    ;   nonvar(List), List = [H|T]
    ->  '$lists_max_member_'(T, H, Max)
    ;   '$lists_no_rule'(lists:max_member(Max, List), max_member/2)
    ).

'$lists_max_member_'(L, Max0, Max) :-
    var(L), !,
    '$lists_no_rule'(lists:max_member_(L, Max0, Max), max_member_/3).
'$lists_max_member_'([], Max0, Max) :- !,
    Max = Max0.
'$lists_max_member_'([H|T], Max0, Max) :- !,
    (   H @=< Max0
    ->  Max1 = Max0
    ;   Max1 = H
    ),
    '$lists_max_member_'(T, Max1, Max).
'$lists_max_member_'(L, Max0, Max) :-
    '$lists_no_rule'(lists:max_member_(L, Max0, Max), max_member_/3).

%% min_member(-Min, +List)
%  Min is the smallest element of List in the standard order of terms;
%  fails on the empty list.
min_member(Min, List) :-
    (   List == []
    ->  fail
    ;   nonvar(List), List = [H|T]
    ->  '$lists_min_member_'(T, H, Min)
    ;   '$lists_no_rule'(lists:min_member(Min, List), min_member/2)
    ).

'$lists_min_member_'(L, Min0, Min) :-
    var(L), !,
    '$lists_no_rule'(lists:min_member_(L, Min0, Min), min_member_/3).
'$lists_min_member_'([], Min0, Min) :- !,
    Min = Min0.
'$lists_min_member_'([H|T], Min0, Min) :- !,
    (   H @>= Min0
    ->  Min1 = Min0
    ;   Min1 = H
    ),
    '$lists_min_member_'(T, Min1, Min).
'$lists_min_member_'(L, Min0, Min) :-
    '$lists_no_rule'(lists:min_member_(L, Min0, Min), min_member_/3).

%% max_member(:Pred, -Max, +List)
%  Max is the largest element of List by the order call(Pred, X, Y)
%  (X is at most Y); fails on the empty list.
max_member(Pred, Max, List) :-
    (   List == []
    ->  fail
    ;   nonvar(List), List = [H|T]
    ->  '$lists_max_member_'(T, Pred, H, Max)
    ;   '$lists_no_rule'(lists:max_member(Pred, Max, List), max_member/3)
    ).

'$lists_max_member_'(L, Pred, Max0, Max) :-
    var(L), !,
    '$lists_no_rule'(lists:max_member_(L, Pred, Max0, Max), max_member_/4).
'$lists_max_member_'([], _, Max0, Max) :- !,
    Max = Max0.
'$lists_max_member_'([H|T], Pred, Max0, Max) :- !,
    (   call(Pred, H, Max0)
    ->  Max1 = Max0
    ;   Max1 = H
    ),
    '$lists_max_member_'(T, Pred, Max1, Max).
'$lists_max_member_'(L, Pred, Max0, Max) :-
    '$lists_no_rule'(lists:max_member_(L, Pred, Max0, Max), max_member_/4).

%% min_member(:Pred, -Min, +List)
%  Min is the smallest element of List by the order call(Pred, X, Y)
%  (X is at most Y); fails on the empty list.
min_member(Pred, Min, List) :-
    (   List == []
    ->  fail
    ;   nonvar(List), List = [H|T]
    ->  '$lists_min_member_'(T, Pred, H, Min)
    ;   '$lists_no_rule'(lists:min_member(Pred, Min, List), min_member/3)
    ).

'$lists_min_member_'(L, Pred, Min0, Min) :-
    var(L), !,
    '$lists_no_rule'(lists:min_member_(L, Pred, Min0, Min), min_member_/4).
'$lists_min_member_'([], _, Min0, Min) :- !,
    Min = Min0.
'$lists_min_member_'([H|T], Pred, Min0, Min) :- !,
    (   call(Pred, Min0, H)
    ->  Min1 = Min0
    ;   Min1 = H
    ),
    '$lists_min_member_'(T, Pred, Min1, Min).
'$lists_min_member_'(L, Pred, Min0, Min) :-
    '$lists_no_rule'(lists:min_member_(L, Pred, Min0, Min), min_member_/4).

%  ------------------------------------------------------------ numbers

%% sum_list(+List, -Sum)
%  Sum is the sum of the numbers in List (0 for the empty list).
sum_list(Xs, Sum) :-
    (   is_list(Xs)
    ->  '$lists_sum_list'(Xs, 0, Sum)
    ;   '$lists_sum_list_ssu'(Xs, 0, Sum)
    ).

%% sumlist(+List, -Sum)
%  Old name of sum_list/2.
sumlist(Xs, Sum) :-
    sum_list(Xs, Sum).

'$lists_sum_list'([], Sum, Sum).
'$lists_sum_list'([X|Xs], Sum0, Sum) :-
    Sum1 is Sum0 + X,
    '$lists_sum_list'(Xs, Sum1, Sum).

% Not a proper list: the rules as SWI's => would match them.
'$lists_sum_list_ssu'(L, S0, S) :-
    var(L), !,
    '$lists_no_rule'(lists:sum_list(L, S0, S), sum_list/3).
'$lists_sum_list_ssu'([], S0, S) :- !,
    S = S0.
'$lists_sum_list_ssu'([X|Xs], S0, S) :- !,
    S1 is S0 + X,
    '$lists_sum_list_ssu'(Xs, S1, S).
'$lists_sum_list_ssu'(L, S0, S) :-
    '$lists_no_rule'(lists:sum_list(L, S0, S), sum_list/3).

%% max_list(+List, -Max)
%  Max is the largest number in List (by arithmetic comparison); fails on
%  the empty list.
max_list(Xs, Max) :-
    (   is_list(Xs)
    ->  Xs = [H|T],
        '$lists_max_list'(T, H, Max)
    ;   nonvar(Xs), Xs = [H|T]
    ->  '$lists_max_list_ssu'(T, H, Max)
    ;   '$lists_no_rule'(lists:max_list(Xs, Max), max_list/2)
    ).

'$lists_max_list'([], Max, Max).
'$lists_max_list'([H|T], Max0, Max) :-
    Max1 is max(H, Max0),
    '$lists_max_list'(T, Max1, Max).

'$lists_max_list_ssu'(L, M0, M) :-
    var(L), !,
    '$lists_no_rule'(lists:max_list(L, M0, M), max_list/3).
'$lists_max_list_ssu'([], M0, M) :- !,
    M = M0.
'$lists_max_list_ssu'([H|T], M0, M) :- !,
    M1 is max(H, M0),
    '$lists_max_list_ssu'(T, M1, M).
'$lists_max_list_ssu'(L, M0, M) :-
    '$lists_no_rule'(lists:max_list(L, M0, M), max_list/3).

%% min_list(+List, -Min)
%  Min is the smallest number in List (by arithmetic comparison); fails
%  on the empty list.
min_list(Xs, Min) :-
    (   is_list(Xs)
    ->  Xs = [H|T],
        '$lists_min_list'(T, H, Min)
    ;   nonvar(Xs), Xs = [H|T]
    ->  '$lists_min_list_ssu'(T, H, Min)
    ;   '$lists_no_rule'(lists:min_list(Xs, Min), min_list/2)
    ).

'$lists_min_list'([], Min, Min).
'$lists_min_list'([H|T], Min0, Min) :-
    Min1 is min(H, Min0),
    '$lists_min_list'(T, Min1, Min).

'$lists_min_list_ssu'(L, M0, M) :-
    var(L), !,
    '$lists_no_rule'(lists:min_list(L, M0, M), min_list/3).
'$lists_min_list_ssu'([], M0, M) :- !,
    M = M0.
'$lists_min_list_ssu'([H|T], M0, M) :- !,
    M1 is min(H, M0),
    '$lists_min_list_ssu'(T, M1, M).
'$lists_min_list_ssu'(L, M0, M) :-
    '$lists_no_rule'(lists:min_list(L, M0, M), min_list/3).

%% numlist(+Low, +High, -List)
%  List is [Low, Low+1, ..., High]; fails if High < Low.
numlist(L, U, Ns) :-
    '$lists_must_be'(integer, L, numlist/3),
    '$lists_must_be'(integer, U, numlist/3),
    L =< U,
    '$lists_numlist_'(L, U, Ns).

'$lists_numlist_'(U, U, List) :-
    !,
    List = [U].
'$lists_numlist_'(L, U, [L|Ns]) :-
    L2 is L + 1,
    '$lists_numlist_'(L2, U, Ns).

%  ------------------------------------------------------------ sets

%% is_set(@Set)
%  Set is a proper list without duplicates (by ==).
is_set(Set) :-
    is_list(Set),
    length(Set, Len),
    sort(Set, Sorted),
    length(Sorted, Len).

%% list_to_set(+List, -Set)
%  Set has the elements of List without duplicates (by ==), keeping the
%  first occurrence of each, in order.
list_to_set(List, Set) :-
    '$lists_must_be'(list, List, list_to_set/2),
    '$lists_number_list'(List, 1, Numbered),
    keysort(Numbered, ONum),
    '$lists_remove_dup_keys'(ONum, NumSet),
    '$lists_flip_pairs'(NumSet, Flipped),
    keysort(Flipped, ONumSet),
    pairs_values(ONumSet, Set).

'$lists_number_list'([], _, []).
'$lists_number_list'([H|T0], N, [H-N|T]) :-
    N1 is N + 1,
    '$lists_number_list'(T0, N1, T).

'$lists_remove_dup_keys'([], []).
'$lists_remove_dup_keys'([H|T0], [H|T]) :-
    H = V-_,
    '$lists_remove_same_key'(T0, V, T1),
    '$lists_remove_dup_keys'(T1, T).

'$lists_remove_same_key'([V1-_|T0], V, T) :-
    V1 == V,
    !,
    '$lists_remove_same_key'(T0, V, T).
'$lists_remove_same_key'(L, _, L).

'$lists_flip_pairs'([], []).
'$lists_flip_pairs'([K-V|T0], [V-K|T]) :-
    '$lists_flip_pairs'(T0, T).

%% intersection(+Set1, +Set2, -Set3)
%  Set3 has the elements of Set1 that are in Set2 (by memberchk/2).
intersection(L1, L2, I) :-
    var(L1), !,
    '$lists_no_rule'(lists:intersection(L1, L2, I), intersection/3).
intersection([], _, Set) :- !,
    Set = [].
intersection([X|T], L, Intersect) :- !,
    (   memberchk(X, L)
    ->  Intersect = [X|R]
    ;   Intersect = R
    ),
    intersection(T, L, R).
intersection(L1, L2, I) :-
    '$lists_no_rule'(lists:intersection(L1, L2, I), intersection/3).

%% union(+Set1, +Set2, -Set3)
%  Set3 is Set2 preceded by the elements of Set1 not in Set2.
union(L1, L2, U) :-
    var(L1), !,
    '$lists_no_rule'(lists:union(L1, L2, U), union/3).
union([], L0, L) :- !,
    L = L0.
union([H|T], L, Union) :- !,
    (   memberchk(H, L)
    ->  Union = R
    ;   Union = [H|R]
    ),
    union(T, L, R).
union(L1, L2, U) :-
    '$lists_no_rule'(lists:union(L1, L2, U), union/3).

%% subset(+SubSet, +Set)
%  Every element of SubSet is in Set (by memberchk/2).
subset(L1, L2) :-
    var(L1), !,
    '$lists_no_rule'(lists:subset(L1, L2), subset/2).
subset([], _) :- !.
subset([E|R], Set) :- !,
    memberchk(E, Set),
    subset(R, Set).
subset(L1, L2) :-
    '$lists_no_rule'(lists:subset(L1, L2), subset/2).

%% subtract(+Set, +Delete, -Result)
%  Result has the elements of Set that are not in Delete (by memberchk/2).
subtract(L1, L2, R) :-
    var(L1), !,
    '$lists_no_rule'(lists:subtract(L1, L2, R), subtract/3).
subtract([], _, R) :- !,
    R = [].
subtract([E|T], D, R) :- !,
    (   memberchk(E, D)
    ->  R = R1
    ;   R = [E|R1]
    ),
    subtract(T, D, R1).
subtract(L1, L2, R) :-
    '$lists_no_rule'(lists:subtract(L1, L2, R), subtract/3).

%  ------------------------------------------------------------ pairs

%% pairs_keys_values(?Pairs, ?Keys, ?Values)
%  Pairs is the list of Key-Value pairs of the corresponding elements of
%  Keys and Values.
pairs_keys_values(Pairs, Keys, Values) :-
    (   nonvar(Pairs)
    ->  '$lists_pairs_keys_values_'(Pairs, Keys, Values)
    ;   nonvar(Keys)
    ->  '$lists_keys_values_pairs'(Keys, Values, Pairs)
    ;   '$lists_values_keys_pairs'(Values, Keys, Pairs)
    ).

'$lists_pairs_keys_values_'([], [], []).
'$lists_pairs_keys_values_'([K-V|Pairs], [K|Keys], [V|Values]) :-
    '$lists_pairs_keys_values_'(Pairs, Keys, Values).

'$lists_keys_values_pairs'([], [], []).
'$lists_keys_values_pairs'([K|Ks], [V|Vs], [K-V|Pairs]) :-
    '$lists_keys_values_pairs'(Ks, Vs, Pairs).

'$lists_values_keys_pairs'([], [], []).
'$lists_values_keys_pairs'([V|Vs], [K|Ks], [K-V|Pairs]) :-
    '$lists_values_keys_pairs'(Vs, Ks, Pairs).

%% pairs_keys(?Pairs, ?Keys)
%  Keys are the keys of the Key-Value list Pairs.
pairs_keys(Pairs, Keys) :-
    '$lists_same_length_as'(Pairs, Keys),
    '$lists_pairs_keys'(Pairs, Keys).

'$lists_pairs_keys'([], []).
'$lists_pairs_keys'([K-_|T0], [K|T]) :-
    '$lists_pairs_keys'(T0, T).

%% pairs_values(?Pairs, ?Values)
%  Values are the values of the Key-Value list Pairs.
pairs_values(Pairs, Values) :-
    '$lists_same_length_as'(Pairs, Values),
    '$lists_pairs_values'(Pairs, Values).

'$lists_pairs_values'([], []).
'$lists_pairs_values'([_-V|T0], [V|T]) :-
    '$lists_pairs_values'(T0, T).

%% group_pairs_by_key(+Pairs, -Joined)
%  Joined has Key-Values for each run of pairs with the same (==) key in
%  the (keysorted) list Pairs.
group_pairs_by_key([], []).
group_pairs_by_key([M-N|T0], [M-[N|TN]|T]) :-
    '$lists_same_key'(M, T0, TN, T1),
    group_pairs_by_key(T1, T).

'$lists_same_key'(M0, [M-N|T0], [N|TN], T) :-
    M0 == M,
    !,
    '$lists_same_key'(M, T0, TN, T).
'$lists_same_key'(_, L, [], L).

%% transpose_pairs(+Pairs, -Transposed)
%  Transposed is Pairs with keys and values swapped, keysorted.
transpose_pairs(Pairs, Transposed) :-
    '$lists_flip_pairs'(Pairs, Flipped),
    keysort(Flipped, Transposed).

%% map_list_to_pairs(:Function, +List, -Keyed)
%  Keyed has K-E for each element E of List, where call(Function, E, K).
map_list_to_pairs(Function, List, Pairs) :-
    '$lists_map_list_to_pairs'(List, Function, Pairs).

'$lists_map_list_to_pairs'([], _, []).
'$lists_map_list_to_pairs'([H|T0], Pred, [K-H|T]) :-
    call(Pred, H, K),
    '$lists_map_list_to_pairs'(T0, Pred, T).

%  ------------------------------------------------------------ ordsets

%% is_ordset(@Term)
%  Term is a list strictly ascending in the standard order of terms.
is_ordset(Term) :-
    is_list(Term),
    '$ord_is_ordset2'(Term).

'$ord_is_ordset2'([]).
'$ord_is_ordset2'([H|T]) :-
    '$ord_is_ordset3'(T, H).

'$ord_is_ordset3'([], _).
'$ord_is_ordset3'([H2|T], H) :-
    H2 @> H,
    '$ord_is_ordset3'(T, H2).

%% ord_empty(?Set)
%  Set is the empty ordered set.
ord_empty([]).

%% ord_seteq(+Set1, +Set2)
%  The ordered sets are equal.
ord_seteq(Set1, Set2) :-
    Set1 == Set2.

%% list_to_ord_set(+List, -OrdSet)
%  OrdSet is List sorted, without duplicates.
list_to_ord_set(List, Set) :-
    sort(List, Set).

%% ord_memberchk(+Element, +OrdSet)
%  Element is (==) an element of OrdSet.
ord_memberchk(Item, [X1,X2,X3,X4|Xs]) :-
    !,
    compare(R4, Item, X4),
    (   R4 = (>) -> ord_memberchk(Item, Xs)
    ;   R4 = (<) ->
        compare(R2, Item, X2),
        (   R2 = (>) -> Item == X3
        ;   R2 = (<) -> Item == X1
        ;   true
        )
    ;   true
    ).
ord_memberchk(Item, [X1,X2|Xs]) :-
    !,
    compare(R2, Item, X2),
    (   R2 = (>) -> ord_memberchk(Item, Xs)
    ;   R2 = (<) -> Item == X1
    ;   true
    ).
ord_memberchk(Item, [X1]) :-
    Item == X1.

%% ord_add_element(+Set, +Element, -NewSet)
%  NewSet is Set with Element added.
ord_add_element([], El, [El]).
ord_add_element([H|T], El, Add) :-
    compare(Order, H, El),
    '$ord_addel'(Order, H, T, El, Add).

'$ord_addel'(<, H, T, El, [H|Add]) :-
    ord_add_element(T, El, Add).
'$ord_addel'(=, H, T, _El, [H|T]).
'$ord_addel'(>, H, T, El, [El,H|T]).

%% ord_del_element(+Set, +Element, -NewSet)
%  NewSet is Set without Element.
ord_del_element([], _El, []).
ord_del_element([H|T], El, Del) :-
    compare(Order, H, El),
    '$ord_delel'(Order, H, T, El, Del).

'$ord_delel'(<, H, T, El, [H|Del]) :-
    ord_del_element(T, El, Del).
'$ord_delel'(=, _H, T, _El, T).
'$ord_delel'(>, H, T, _El, [H|T]).

%% ord_selectchk(+Item, ?Set1, ?Set2)
%  Set2 is Set1 without Item, which must be in Set1.
ord_selectchk(Item, [X|Set1], [X|Set2]) :-
    X @< Item,
    !,
    ord_selectchk(Item, Set1, Set2).
ord_selectchk(Item, [Item|Set1], Set1) :-
    (   Set1 == []
    ->  true
    ;   Set1 = [Y|_]
    ->  Item @< Y
    ).

%% ord_intersect(+Set1, +Set2)
%  The ordered sets have an element in common.
ord_intersect([H1|T1], L2) :-
    '$ord_intersect_'(L2, H1, T1).

'$ord_intersect_'([H2|T2], H1, T1) :-
    compare(Order, H1, H2),
    '$ord_intersect__'(Order, H1, T1, H2, T2).

'$ord_intersect__'(<, _H1, T1, H2, T2) :-
    '$ord_intersect_'(T1, H2, T2).
'$ord_intersect__'(=, _H1, _T1, _H2, _T2).
'$ord_intersect__'(>, H1, T1, _H2, T2) :-
    '$ord_intersect_'(T2, H1, T1).

%% ord_disjoint(+Set1, +Set2)
%  The ordered sets have no element in common.
ord_disjoint(Set1, Set2) :-
    \+ ord_intersect(Set1, Set2).

%% ord_intersect(+Set1, +Set2, -Intersection)
%  Old name of ord_intersection/3.
ord_intersect(Set1, Set2, Intersection) :-
    ord_intersection(Set1, Set2, Intersection).

%% ord_intersection(+Set1, +Set2, -Intersection)
%  Intersection has the elements common to both ordered sets.
ord_intersection(Set1, Set2, Intersection) :-
    (   Intersection == []
    ->  ord_disjoint(Set1, Set2)
    ;   '$ord_intersection_'(Set1, Set2, Intersection)
    ).

'$ord_intersection_'([], _Int, []).
'$ord_intersection_'([H1|T1], L2, Int) :-
    '$ord_isect2'(L2, H1, T1, Int).

'$ord_isect2'([], _H1, _T1, []).
'$ord_isect2'([H2|T2], H1, T1, Int) :-
    compare(Order, H1, H2),
    '$ord_isect3'(Order, H1, T1, H2, T2, Int).

'$ord_isect3'(<, _H1, T1, H2, T2, Int) :-
    '$ord_isect2'(T1, H2, T2, Int).
'$ord_isect3'(=, H1, T1, _H2, T2, [H1|Int]) :-
    '$ord_intersection_'(T1, T2, Int).
'$ord_isect3'(>, H1, T1, _H2, T2, Int) :-
    '$ord_isect2'(T2, H1, T1, Int).

%% ord_intersection(+Set1, +Set2, ?Intersection, ?Difference)
%  Intersection is as ord_intersection/3; Difference is Set2 minus Set1.
ord_intersection([], L, [], L) :- !.
ord_intersection([_|_], [], [], []) :- !.
ord_intersection([H1|T1], [H2|T2], Intersection, Difference) :-
    compare(Diff, H1, H2),
    '$ord_intersection2'(Diff, H1, T1, H2, T2, Intersection, Difference).

'$ord_intersection2'(=, H1, T1, _H2, T2, [H1|T], Difference) :-
    ord_intersection(T1, T2, T, Difference).
'$ord_intersection2'(<, _, T1, H2, T2, Intersection, Difference) :-
    ord_intersection(T1, [H2|T2], Intersection, Difference).
'$ord_intersection2'(>, H1, T1, H2, T2, Intersection, [H2|HDiff]) :-
    ord_intersection([H1|T1], T2, Intersection, HDiff).

%% ord_intersection(+PowerSet, -Intersection)
%  Intersection is the intersection of the ordered sets in PowerSet.
ord_intersection(PowerSet, Intersection) :-
    '$lists_must_be'(list, PowerSet, ord_intersection/2),
    '$ord_key_by_length'(PowerSet, Pairs),
    keysort(Pairs, [_-S|Sorted]),
    '$ord_l_int'(Sorted, S, Intersection).

'$ord_key_by_length'([], []).
'$ord_key_by_length'([H|T0], [L-H|T]) :-
    (   is_list(H)
    ->  length(H, L),
        '$ord_key_by_length'(T0, T)
    ;   throw(error(type_error(list, H), ord_intersection/2))
    ).

'$ord_l_int'(_, S, I) :-
    S == [], !,
    I = [].
'$ord_l_int'([], S, I) :- !,
    I = S.
'$ord_l_int'([_-H|T], S0, S) :-
    ord_intersection(S0, H, S1),
    '$ord_l_int'(T, S1, S).

%% ord_subset(+Sub, +Super)
%  Every element of the ordered set Sub is in Super.
ord_subset([], _).
ord_subset([H1|T1], [H2|T2]) :-
    compare(Order, H1, H2),
    '$ord_subset_'(Order, H1, T1, T2).

'$ord_subset_'(>, H1, T1, [H2|T2]) :-
    compare(Order, H1, H2),
    '$ord_subset_'(Order, H1, T1, T2).
'$ord_subset_'(=, _, T1, T2) :-
    ord_subset(T1, T2).

%% ord_subtract(+Set, +Delete, -Remaining)
%  Remaining has the elements of the ordered set Set not in Delete.
ord_subtract(A, _, Diff) :-
    A == [], !,
    Diff = [].
ord_subtract(A, B, Diff) :-
    B == [], !,
    Diff = A.
ord_subtract(A, B, Diff) :-
    nonvar(A), A = [H1|T1], !,
    '$ord_diff21'(B, H1, T1, Diff).
ord_subtract(A, B, Diff) :-
    '$lists_no_rule'(ordsets:ord_subtract(A, B, Diff), ord_subtract/3).

'$ord_diff21'([], H1, T1, [H1|T1]).
'$ord_diff21'([H2|T2], H1, T1, Diff) :-
    compare(Order, H1, H2),
    '$ord_diff3'(Order, H1, T1, H2, T2, Diff).

'$ord_diff12'([], _H2, _T2, []).
'$ord_diff12'([H1|T1], H2, T2, Diff) :-
    compare(Order, H1, H2),
    '$ord_diff3'(Order, H1, T1, H2, T2, Diff).

'$ord_diff3'(<, H1, T1, H2, T2, [H1|Diff]) :-
    '$ord_diff12'(T1, H2, T2, Diff).
'$ord_diff3'(=, _H1, T1, _H2, T2, Diff) :-
    ord_subtract(T1, T2, Diff).
'$ord_diff3'(>, H1, T1, _H2, T2, Diff) :-
    '$ord_diff21'(T2, H1, T1, Diff).

%% ord_union(+SetOfSets, -Set)
%  Set is the union of the ordered sets in the list SetOfSets.
ord_union(Sets, Union) :-
    (   Sets == []
    ->  Union = []
    ;   nonvar(Sets), Sets = [_|_]
    ->  length(Sets, NumberOfSets),
        '$ord_union_all'(NumberOfSets, Sets, Union, [])
    ;   '$lists_no_rule'(ordsets:ord_union(Sets, Union), ord_union/2)
    ).

'$ord_union_all'(N, Sets0, Union, Sets) :-
    (   N =:= 1
    ->  Sets0 = [Union|Sets]
    ;   N =:= 2
    ->  Sets0 = [Set1,Set2|Sets],
        ord_union(Set1, Set2, Union)
    ;   A is N >> 1,
        Z is N - A,
        '$ord_union_all'(A, Sets0, X, Sets1),
        '$ord_union_all'(Z, Sets1, Y, Sets),
        ord_union(X, Y, Union)
    ).

%% ord_union(+Set1, +Set2, -Union)
%  Union is the union of the two ordered sets.
ord_union(A, B, U) :-
    var(A), !,
    '$lists_no_rule'(ordsets:ord_union(A, B, U), ord_union/3).
ord_union([], Set2, Union) :- !,
    Union = Set2.
ord_union([H1|T1], L2, Union) :- !,
    '$ord_union2'(L2, H1, T1, Union).
ord_union(A, B, U) :-
    '$lists_no_rule'(ordsets:ord_union(A, B, U), ord_union/3).

'$ord_union2'(L, H1, T1, U) :-
    var(L), !,
    '$lists_no_rule'(ordsets:union2(L, H1, T1, U), union2/4).
'$ord_union2'([], H1, T1, Union) :- !,
    Union = [H1|T1].
'$ord_union2'([H2|T2], H1, T1, Union) :- !,
    compare(Order, H1, H2),
    '$ord_union3'(Order, H1, T1, H2, T2, Union).
'$ord_union2'(L, H1, T1, U) :-
    '$lists_no_rule'(ordsets:union2(L, H1, T1, U), union2/4).

'$ord_union3'(<, H1, T1, H2, T2, Union) :-
    Union = [H1|Union0],
    '$ord_union2'(T1, H2, T2, Union0).
'$ord_union3'(=, H1, T1, _H2, T2, Union) :-
    Union = [H1|Union0],
    ord_union(T1, T2, Union0).
'$ord_union3'(>, H1, T1, H2, T2, Union) :-
    Union = [H2|Union0],
    '$ord_union2'(T2, H1, T1, Union0).

%% ord_union(+Set1, +Set2, -Union, -New)
%  As ord_union/3; New has the elements of Set2 not in Set1.
ord_union([], Set2, Set2, Set2).
ord_union([H|T], Set2, Union, New) :-
    '$ord_union_1'(Set2, H, T, Union, New).

'$ord_union_1'([], H, T, [H|T], []).
'$ord_union_1'([H2|T2], H, T, Union, New) :-
    compare(Order, H, H2),
    '$ord_union'(Order, H, T, H2, T2, Union, New).

'$ord_union'(<, H, T, H2, T2, [H|Union], New) :-
    '$ord_union_2'(T, H2, T2, Union, New).
'$ord_union'(>, H, T, H2, T2, [H2|Union], [H2|New]) :-
    '$ord_union_1'(T2, H, T, Union, New).
'$ord_union'(=, H, T, _, T2, [H|Union], New) :-
    ord_union(T, T2, Union, New).

'$ord_union_2'([], H2, T2, [H2|T2], [H2|T2]).
'$ord_union_2'([H|T], H2, T2, Union, New) :-
    compare(Order, H, H2),
    '$ord_union'(Order, H, T, H2, T2, Union, New).

%% ord_symdiff(+Set1, +Set2, ?Difference)
%  Difference has the elements in exactly one of the ordered sets.
ord_symdiff([], Set2, Set2).
ord_symdiff([H1|T1], Set2, Difference) :-
    '$ord_symdiff'(Set2, H1, T1, Difference).

'$ord_symdiff'([], H1, T1, [H1|T1]).
'$ord_symdiff'([H2|T2], H1, T1, Difference) :-
    compare(Order, H1, H2),
    '$ord_symdiff'(Order, H1, T1, H2, T2, Difference).

'$ord_symdiff'(<, H1, Set1, H2, T2, [H1|Difference]) :-
    '$ord_symdiff'(Set1, H2, T2, Difference).
'$ord_symdiff'(=, _, T1, _, T2, Difference) :-
    ord_symdiff(T1, T2, Difference).
'$ord_symdiff'(>, H1, T1, H2, Set2, [H2|Difference]) :-
    '$ord_symdiff'(Set2, H1, T1, Difference).

%% subseq(?List, ?Sub, ?Complement)
%  Sub and Complement are the elements of List, each in List's order,
%  split between them (SWI-Prolog's library(lists)).
subseq([], [], []).
subseq([H|T0], T1, [H|C]) :-
    subseq(T0, T1, C).
subseq([H|T0], [H|T1], C) :-
    subseq(T0, T1, C).

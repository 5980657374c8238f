%% SWI-Prolog's plunit: unit tests for knowledge bases.
%
%  Between :- begin_tests(Unit) and :- end_tests(Unit), clauses of test/1
%  and test/2 are tests of Unit (the loader keeps them as
%  '$plunit_test'(Unit, Name, Options, Line) clauses). run_tests/0,1 runs
%  them and reports as SWI-Prolog 9 does: a failed test as
%  "ERROR: File:Line:" and "test Unit:Name: why", then the totals; it
%  fails when a test failed, so `envision -g run_tests -t halt` exits 1.
%  The report leaves out SWI's timings (so that it is the same from run
%  to run) and its progress lines.
%
%  Options (SWI's): true(Cond) or a bare comparison (Cond must hold after
%  Body), fail/false, throws(E), error(E), all(X Cmp L), set(X Cmp L),
%  nondet, setup(G), cleanup(G), forall(Gen), condition(G), blocked(Why),
%  fixme(Why); a single option or a list.

:- dynamic('$plunit_test'/4).
:- dynamic('$plunit_unit'/3).
:- dynamic('$plunit_result'/3).

%% begin_tests(+Unit)
%  Start the tests of Unit (a directive).
begin_tests(Unit) :-
    begin_tests(Unit, []).

%% begin_tests(+Unit, +Options)
%  Start the tests of Unit with unit options (setup/cleanup are run around
%  the unit; others are accepted).
begin_tests(Unit, Options) :-
    must_be(atom, Unit),
    (   prolog_load_context(file, File)
    ->  true
    ;   File = user
    ),
    retractall('$plunit_test'(Unit, _, _, _)),
    retractall('$plunit_unit'(Unit, _, _)),
    assertz('$plunit_unit'(Unit, File, Options)),
    '$plunit_open'(Unit).

%% end_tests(+Unit)
%  End the tests of Unit (a directive).
end_tests(Unit) :-
    '$plunit_close'(Unit).

%% run_tests
%  Run every test of every unit, report, and fail if one failed.
run_tests :-
    findall(U, '$plunit_unit'(U, _, _), Us),
    '$pu_run_units'(Us).

%% run_tests(+Spec)
%  Run the tests of a unit (Unit), of one test (Unit:Test) or of a list of
%  these, report, and fail if one failed.
run_tests(Spec) :-
    (   is_list(Spec)
    ->  Specs = Spec
    ;   Specs = [Spec]
    ),
    '$pu_run_units'(Specs).

'$pu_run_units'(Specs) :-
    retractall('$plunit_result'(_, _, _)),
    forall(member(S, Specs), '$pu_run_spec'(S)),
    '$pu_report'.

'$pu_run_spec'(Var) :-
    var(Var), !,
    throw(error(instantiation_error, run_tests/1)).
'$pu_run_spec'(Unit:Test) :- !,
    '$pu_unit'(Unit, File, UOpts),
    '$pu_unit_around'(UOpts,
        forall(clause('$plunit_test'(Unit, Test, _, Line), _),
               '$pu_run_test'(Unit, File, Test, Line))).
'$pu_run_spec'(Unit) :-
    '$pu_unit'(Unit, File, UOpts),
    '$pu_unit_around'(UOpts,
        forall(clause('$plunit_test'(Unit, Test, _, Line), _),
               '$pu_run_test'(Unit, File, Test, Line))).

'$pu_unit'(Unit, File, UOpts) :-
    (   '$plunit_unit'(Unit, File, UOpts)
    ->  true
    ;   throw(error(existence_error(unit_test, Unit), run_tests/1))
    ).

'$pu_unit_around'(UOpts, Goal) :-
    (   '$pu_option'(setup(S), UOpts) -> once(S) ; true ),
    call(Goal),
    (   '$pu_option'(cleanup(C), UOpts) -> ignore(C) ; true ).

'$pu_option'(O, Opts) :-
    is_list(Opts), !,
    memberchk(O, Opts).
'$pu_option'(O, O).

% The options of a test as a list; a bare comparison is true(Cmp). The
% options keep sharing their variables with the body.
'$pu_options'(Opts0, Opts) :-
    (   is_list(Opts0) -> L = Opts0 ; L = [Opts0] ),
    '$pu_canonical_list'(L, Opts).

'$pu_canonical_list'([], []).
'$pu_canonical_list'([O0|Os0], [O|Os]) :-
    '$pu_canonical'(O0, O),
    '$pu_canonical_list'(Os0, Os).

'$pu_canonical'(O, true(O)) :-
    compound(O),
    functor(O, F, 2),
    memberchk(F, [==, =, =:=, =@=, \==, \=, @<, @>, @=<, @>=, <, >, =<, >=, =\=]), !.
'$pu_canonical'(false, fail) :- !.
'$pu_canonical'(error(E), throws(error(E, _))) :- !.
'$pu_canonical'(O, O).

'$pu_run_test'(Unit, File, Test, Line) :-
    clause('$plunit_test'(Unit, Test, Opts0, Line), Body),
    '$pu_options'(Opts0, Opts),
    (   memberchk(blocked(_), Opts)
    ->  assertz('$plunit_result'(Unit:Test, blocked, none))
    ;   memberchk(condition(C), Opts), \+ catch(C, _, fail)
    ->  true
    ;   memberchk(forall(Gen), Opts)
    ->  forall(catch(Gen, _, fail), '$pu_run_once'(Unit, File, Test, Line, Opts, Body))
    ;   '$pu_run_once'(Unit, File, Test, Line, Opts, Body)
    ).

'$pu_run_once'(Unit, File, Test, Line, Opts, Body) :-
    (   memberchk(setup(S), Opts)
    ->  (   catch(once(S), E, true)
        ->  (   var(E) -> Setup = ok ; Setup = setup_failed(throw(E)) )
        ;   Setup = setup_failed(false)
        )
    ;   Setup = ok
    ),
    (   Setup == ok
    ->  '$pu_outcome'(Opts, Body, Outcome),
        (   memberchk(cleanup(Cl), Opts) -> ignore(catch(Cl, _, true)) ; true )
    ;   Outcome = failed(Setup)
    ),
    (   memberchk(fixme(_), Opts)
    ->  Kind = fixme
    ;   Kind = normal
    ),
    '$pu_record'(Outcome, Kind, Unit, File, Test, Line).

'$pu_record'(passed, Kind, Unit, _, Test, _) :-
    assertz('$plunit_result'(Unit:Test, passed, Kind)).
'$pu_record'(nondet, Kind, Unit, File, Test, Line) :-
    '$pu_print'(warning, "~w:~w:~n    test ~q: Test succeeded with choicepoint", [File, Line, Unit:Test]),
    assertz('$plunit_result'(Unit:Test, passed, Kind)).
'$pu_record'(failed(Why), fixme, Unit, _, Test, _) :- !,
    assertz('$plunit_result'(Unit:Test, failed, fixme)).
'$pu_record'(failed(Why), normal, Unit, File, Test, Line) :-
    '$pu_failure_lines'(Why, Text),
    '$pu_print'(error, "~w:~w:~n    test ~q: ~w", [File, Line, Unit:Test, Text]),
    assertz('$plunit_result'(Unit:Test, failed, normal)).

% What running the test's body gave: passed, nondet or failed(Why).
'$pu_outcome'(Opts, Body, Outcome) :-
    (   memberchk(fail, Opts)
    ->  (   catch(Body, E, true)
        ->  (   var(E) -> Outcome = failed(succeeded) ; Outcome = failed(throw(E)) )
        ;   Outcome = passed
        )
    ;   memberchk(throws(Expected), Opts)
    ->  (   catch(Body, E, true)
        ->  (   var(E)
            ->  Outcome = failed(no_exception(Expected))
            ;   subsumes_term(Expected, E)
            ->  Outcome = passed
            ;   Outcome = failed(wrong_error(Expected, E))
            )
        ;   Outcome = failed(failed)
        )
    ;   (   memberchk(all(Cmp), Opts) -> Type = all
        ;   memberchk(set(Cmp), Opts) -> Type = set
        )
    ->  Cmp =.. [Op, X, Expected0],
        (   catch(findall(X, Body, Got0), E, true)
        ->  true
        ;   true
        ),
        (   nonvar(E)
        ->  Outcome = failed(throw(E))
        ;   (   Type == set
            ->  sort(Got0, Got), sort(Expected0, Expected)
            ;   Got = Got0, Expected = Expected0
            ),
            C2 =.. [Op, Got, Expected],
            (   catch(C2, _, fail)
            ->  Outcome = passed
            ;   Outcome = failed(wrong_answer(Type, Expected, Got))
            )
        )
    ;   '$pu_true'(Opts, Body, Outcome)
    ).

'$pu_true'(Opts, Body, Outcome) :-
    '$pu_det_base'(D),
    '$cp_height'(H0),
    (   catch(Body, E, true),
        '$cp_height'(H1)
    ->  (   nonvar(E)
        ->  Outcome = failed(throw(E))
        ;   '$pu_check'(Opts, Check),
            (   Check \== ok
            ->  Outcome = failed(Check)
            ;   H1 - H0 > D, \+ memberchk(nondet, Opts)
            ->  Outcome = nondet
            ;   Outcome = passed
            )
        )
    ;   Outcome = failed(failed)
    ).

% The choicepoints a deterministic body leaves at the measuring point.
'$pu_det_base'(D) :-
    '$cp_height'(H0),
    (   catch(true, _, true),
        '$cp_height'(H1)
    ->  D is H1 - H0
    ;   D = 0
    ).

% ok, or why the first true(Cond) option does not hold.
'$pu_check'([], ok).
'$pu_check'([O|Os], Check) :-
    (   O = true(C)
    ->  (   catch(C, E, true)
        ->  (   var(E)
            ->  '$pu_check'(Os, Check)
            ;   Check = cmp_error(E)
            )
        ;   Check = wrong_answer(C)
        )
    ;   '$pu_check'(Os, Check)
    ).

% SWI-Prolog's words for a failure.
'$pu_failure_lines'(failed, failed).
'$pu_failure_lines'(succeeded, 'must fail but succeeded').
'$pu_failure_lines'(no_exception(E), Text) :-
    format(atom(Text), "test must raise error ~q but succeeded", [E]).
'$pu_failure_lines'(throw(E), Text) :-
    '$pu_error_text'(E, M),
    format(atom(Text), "received error: ~w", [M]).
'$pu_failure_lines'(cmp_error(E), Text) :-
    '$pu_error_text'(E, M),
    format(atom(Text), "Comparison error: ~w", [M]).
'$pu_failure_lines'(wrong_error(Ex, E), Text) :-
    copy_term(Ex-E, Ex1-E1),
    numbervars(Ex1-E1, 0, _),
    format(atom(Text), "wrong error~n    Expected: ~q~n    Got:      ~q", [Ex1, E1]).
'$pu_failure_lines'(wrong_answer(Cmp), Text) :-
    Cmp =.. [Op, A, Ex],
    copy_term(Ex-A, Ex1-A1),
    numbervars(Ex1-A1, 0, _),
    format(atom(Text), "wrong answer (compared using ~w)~n    Expected: ~q~n    Got:      ~q", [Op, Ex1, A1]).
'$pu_failure_lines'(wrong_answer(Type, Ex, Got), Text) :-
    format(atom(Text), "wrong \"~w\" answer:~n    Expected: ~q~n       Found: ~q", [Type, Ex, Got]).
'$pu_failure_lines'(setup_failed(throw(E)), Text) :-
    '$pu_error_text'(E, M),
    format(atom(Text), "test setup goal raised error: ~w", [M]).
'$pu_failure_lines'(setup_failed(false), 'test setup goal failed').

'$pu_error_text'(E, M) :-
    '$message_text'(E, M).

% Print a message as SWI-Prolog does, every line after the kind's prefix.
'$pu_print'(Kind, Fmt, Args) :-
    format(atom(Text), Fmt, Args),
    (   Kind == error -> P = 'ERROR: '
    ;   Kind == warning -> P = 'Warning: '
    ;   P = '% '
    ),
    atomic_list_concat(Lines, '\n', Text),
    forall(member(L, Lines), format(user_error, "~w~w~n", [P, L])).

'$pu_report' :-
    aggregate_all(count, '$plunit_result'(_, passed, normal), Passed),
    aggregate_all(count, '$plunit_result'(_, failed, normal), Failed),
    aggregate_all(count, '$plunit_result'(_, blocked, _), Blocked),
    aggregate_all(count, '$plunit_result'(_, _, fixme), Fixme),
    (   Blocked =:= 1
    ->  '$pu_print'(informational, "one test is blocked", [])
    ;   Blocked > 1
    ->  '$pu_print'(informational, "~D tests are blocked", [Blocked])
    ;   true
    ),
    (   Fixme > 0
    ->  aggregate_all(count, '$plunit_result'(_, failed, fixme), FF),
        FP is Fixme - FF,
        '$pu_print'(informational, "FIXME: ~D failed; ~D passed", [FF, FP])
    ;   true
    ),
    (   Passed + Failed + Blocked + Fixme =:= 0
    ->  '$pu_print'(informational, "No tests to run", [])
    ;   Failed =:= 0
    ->  (   Passed =:= 1
        ->  '$pu_print'(informational, "test passed", [])
        ;   '$pu_print'(informational, "All ~D tests passed", [Passed])
        )
    ;   (   Failed =:= 1
        ->  '$pu_print'(error, "1 test failed", [])
        ;   '$pu_print'(error, "~D tests failed", [Failed])
        ),
        '$pu_print'(informational, "~D tests passed", [Passed]),
        fail
    ).

%% SWI-Prolog's library(readutil): whole lines and whole files, for KBs
%% that read scene descriptions, logs or CSV-like data.

%% read_line_to_codes(+Stream, -Codes)
%  The next line of Stream without its newline; -1 at the end of the
%  stream.
read_line_to_codes(S, Codes) :-
    get_code(S, C0),
    (   C0 == -1
    ->  Codes = -1
    ;   '$read_line_codes'(C0, S, Codes)
    ).

'$read_line_codes'(C, S, Codes) :-
    (   C == -1
    ->  Codes = []
    ;   C == 0'\n
    ->  Codes = []
    ;   C == 0'\r, peek_code(S, 0'\n)
    ->  get_code(S, _),
        Codes = []
    ;   Codes = [C|T],
        get_code(S, C1),
        '$read_line_codes'(C1, S, T)
    ).

%% read_line_to_string(+Stream, -String)
%  The next line of Stream as a string, without its newline;
%  end_of_file at the end of the stream.
read_line_to_string(S, String) :-
    read_line_to_codes(S, Codes),
    (   Codes == -1
    ->  String = end_of_file
    ;   string_codes(String, Codes)
    ).

%% read_stream_to_codes(+Stream, -Codes)
%  Everything left on Stream.
read_stream_to_codes(S, Codes) :-
    get_code(S, C),
    '$read_all_codes'(C, S, Codes).

'$read_all_codes'(-1, _, []) :- !.
'$read_all_codes'(C, S, [C|T]) :-
    get_code(S, C1),
    '$read_all_codes'(C1, S, T).

%% read_file_to_string(+File, -String, +Options)
%  The whole text of File (Options are accepted and ignored).
read_file_to_string(File, String, _Options) :-
    setup_call_cleanup(open(File, read, S),
                       read_stream_to_codes(S, Codes),
                       close(S)),
    string_codes(String, Codes).

%% read_file_to_codes(+File, -Codes, +Options)
%  The whole text of File as codes (Options are accepted and ignored).
read_file_to_codes(File, Codes, _Options) :-
    setup_call_cleanup(open(File, read, S),
                       read_stream_to_codes(S, Codes),
                       close(S)).

%% read_file_to_terms(+File, -Terms, +Options)
%  Every term of File, read with read_term/2 (Options are accepted and
%  ignored).
read_file_to_terms(File, Terms, _Options) :-
    setup_call_cleanup(open(File, read, S),
                       '$read_terms'(S, Terms),
                       close(S)).

'$read_terms'(S, Terms) :-
    read_term(S, T, []),
    (   T == end_of_file
    ->  Terms = []
    ;   Terms = [T|Rest],
        '$read_terms'(S, Rest)
    ).

#!/usr/bin/env bash
# The original abductive event-calculus planner (Shanahan's v1.15, under SWI-Prolog) beside
# ours on the chain problems of benches/aec_chain.rs: a robot in a chain of N rooms, goal
# At(nN), flat (primitive Go only) and compound (the recursive GoTo).
#
# Usage: benches/peers/aec-prolog.sh PATH_TO_PLANNER [--rounds K] [--timeout S]
#        [--flat "4 6 …"] [--compound "4 8 …"]
#
# PATH_TO_PLANNER is the planner's source file (planner115.pl). It is not part of this
# project: the script copies it to a temporary folder, drops its first line (a library
# import of the system it was kept in) and its last (an include of that system's tests),
# and supplies the two built-ins it expects of LPA Prolog (init_gensym/1, ticks/1).
# Both planners run warm: each round is one SWI-Prolog process that plans twice and then
# times its runs (until they fill about a second: 3 to 30), and one run of our chain
# example (30 plans, each timed), for K rounds in turn. Printed: the least minimum and the
# median of the rounds' medians of each, and the ratio of those medians.
# Needs swipl (Debian: swi-prolog-nox).
set -euo pipefail
cd "$(dirname "$0")/../.."
PLANNER=${1:?usage: benches/peers/aec-prolog.sh PATH_TO_PLANNER [--rounds K] [--flat "N …"] [--compound "N …"]}
shift
ROUNDS=5
TIMEOUT=60
FLAT="4 6 8 10 12 14 16"
COMPOUND="4 8 10 16 24 32 40"
while [ $# -gt 0 ]; do
    case "$1" in
        --rounds) ROUNDS=$2; shift 2 ;;
        --flat) FLAT=$2; shift 2 ;;
        --compound) COMPOUND=$2; shift 2 ;;
        --timeout) TIMEOUT=$2; shift 2 ;;
        *) echo "aec-prolog.sh: unknown option $1" >&2; exit 2 ;;
    esac
done
[ -r "$PLANNER" ] || { echo "aec-prolog.sh: $PLANNER: cannot read the planner" >&2; exit 2; }
command -v swipl >/dev/null || { echo "aec-prolog.sh: swipl not found (Debian: apt-get install swi-prolog-nox)" >&2; exit 2; }
cargo build --release -q -p hipawo-benches --example chain
CHAIN=target/release/examples/chain
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
sed -e '1{/logicmoo/d}' -e '/abdemo_tests/d' "$PLANNER" > "$WORK/planner.pl"

# The harness: the chain as the planner's axioms, warm-up runs, then timed runs until
# they fill about a second (at least 3, at most 30); prints the times in microseconds.
cat > "$WORK/harness.pl" <<'PL'
:- initialization(main, main).
:- dynamic axiom/2.
:- discontiguous axiom/2.
init_gensym(X) :- reset_gensym(X).
ticks(Z) :- statistics(cputime, S), Z is S * 60.
executable(go(_, _)).
abducible(none).
chain(N, Kind) :-
    retractall(axiom(_, _)),
    assertz(axiom(initiates(go(X, Y), at(Y), T), [holds_at(at(X), T), next(X, Y)])),
    assertz(axiom(terminates(go(X1, _), at(X1), _), [])),
    (   Kind == compound
    ->  assertz(axiom(initiates(goto(Y2), at(Y2), _), [])),
        assertz(axiom(happens(goto(Y3), T3, T3), [holds_at(at(Y3), T3)])),
        assertz(axiom(happens(goto(Y4), T1, T4),
                      [holds_at(at(X4), T1), next(X4, Z4), happens(go(X4, Z4), T2),
                       b(T1, T2), b(T2, T5), happens(goto(Y4), T5, T4),
                       not(clipped(T2, at(Z4), T5))]))
    ;   true
    ),
    assertz(axiom(initially(at(n1)), [])),
    M is N - 1,
    forall(between(1, M, I),
           ( J is I + 1, atom_concat(n, I, A), atom_concat(n, J, B),
             assertz(axiom(next(A, B), [])), assertz(axiom(next(B, A), [])) )).
goal(N, G) :- atom_concat(n, N, Last), G = [holds_at(at(Last), t)].
once_timed(G, Us) :-
    get_time(T0),
    with_output_to(string(_), once(abdemo(G, _))),
    get_time(T1),
    Us is (T1 - T0) * 1e6.
main :-
    current_prolog_flag(argv, [File, NA, Kind]),
    consult(File), atom_number(NA, N),
    chain(N, Kind), goal(N, G),
    once_timed(G, First), once_timed(G, _),
    Reps is max(3, min(30, round(1e6 / max(First, 1)))),
    findall(Us, (between(1, Reps, _), once_timed(G, Us)), Times),
    msort(Times, [Min|Rest]), length(Times, L), H is L // 2, nth0(H, [Min|Rest], Median),
    format("min ~1f us, median ~1f us~n", [Min, Median]).
PL

# Each round prints "min X us, median Y us"; over the rounds: the least minimum and the
# median of the medians.
pick() { sed -E 's/.*min ([0-9.]+) us, median ([0-9.]+) us.*/\1 \2/'; }
stats() { # "min median" of the rounds' lines in file $1
    min=$(cut -d' ' -f1 "$1" | sort -g | head -1)
    med=$(cut -d' ' -f2 "$1" | sort -g | awk '{d[NR]=$1} END {print d[int((NR+1)/2)]}')
    echo "$min $med"
}
printf '| problem | N | Prolog v1.15 min / median (µs) | ours min / median (µs) | ratio (medians) | our resolution steps |\n'
printf '|---|---:|---:|---:|---:|---:|\n'
for kind in flat compound; do
    if [ "$kind" = flat ]; then SIZES=$FLAT; else SIZES=$COMPOUND; fi
    for n in $SIZES; do
        : > "$WORK/prolog" ; : > "$WORK/ours"
        why=""
        for _ in $(seq "$ROUNDS"); do
            status=0
            timeout "$TIMEOUT" swipl "$WORK/harness.pl" -- "$WORK/planner.pl" "$n" "$kind" > "$WORK/line" || status=$?
            if [ "$status" -ne 0 ]; then
                # timeout(1) exits 124 when the time ran out; anything else is the
                # planner or the harness failing (its message went to stderr).
                if [ "$status" -eq 124 ]; then why="no plan within $TIMEOUT s"; else why="v1.15 failed (exit $status)"; fi
                : > "$WORK/prolog"
                break
            fi
            pick < "$WORK/line" >> "$WORK/prolog"
            line=$("$CHAIN" "$n" "$kind" 30)
            echo "$line" | pick >> "$WORK/ours"
            steps=$(echo "$line" | sed -E 's/.*: ([0-9]+) resolution steps.*/\1/')
        done
        if [ ! -s "$WORK/prolog" ]; then
            line=$("$CHAIN" "$n" "$kind" 30)
            echo "$line" | pick > "$WORK/ours"
            steps=$(echo "$line" | sed -E 's/.*: ([0-9]+) resolution steps.*/\1/')
            read -r omin omed < <(stats "$WORK/ours")
            printf '| %s | %s | %s | %s / %s | – | %s |\n' "$kind" "$n" "$why" "$omin" "$omed" "$steps"
            continue
        fi
        read -r pmin pmed < <(stats "$WORK/prolog")
        read -r omin omed < <(stats "$WORK/ours")
        ratio=$(awk -v a="$pmed" -v b="$omed" 'BEGIN {printf "%.0f", a / b}')
        printf '| %s | %s | %s / %s | %s / %s | %s× | %s |\n' "$kind" "$n" "$pmin" "$pmed" "$omin" "$omed" "$ratio" "$steps"
    done
done

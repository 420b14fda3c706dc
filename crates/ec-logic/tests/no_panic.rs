//! Randomly mutated domain files and clauses: the loader answers Ok or Err, never panics.

use ec_logic::domain_file::load_str;
use ec_logic::syntax::{parse_clause, parse_literal, parse_signature, parse_term};
use proptest::prelude::*;
use std::path::Path;

const SEEDS: [&str; 3] = [
    include_str!("../../../domains/aec/paper-navigation.ron"),
    include_str!("../../../domains/aec/ladder.ron"),
    include_str!("../../../domains/aec/shopping.ron"),
];

/// Characters that matter to RON and to the clause syntax.
const ALPHABET: &[char] = &[
    '(', ')', '[', ']', ',', '"', '\'', '\\', ':', '<', '-', '=', '!', '/', '*', ' ', '\n', 'A',
    'T', 'n', '0', '9', '_', '∧', '¬', 'é',
];

fn mutate(text: &str, edits: &[(usize, u8, usize)]) -> String {
    let mut chars: Vec<char> = text.chars().collect();
    for &(pos, kind, c) in edits {
        if chars.is_empty() {
            break;
        }
        let pos = pos % chars.len();
        let c = ALPHABET[c % ALPHABET.len()];
        match kind % 3 {
            0 => {
                chars.remove(pos);
            }
            1 => chars.insert(pos, c),
            _ => chars[pos] = c,
        }
    }
    chars.into_iter().collect()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 400, ..ProptestConfig::default() })]

    #[test]
    fn mutated_domain_files_never_panic(seed in 0usize..3, edits in proptest::collection::vec((any::<usize>(), any::<u8>(), any::<usize>()), 1..8)) {
        let text = mutate(SEEDS[seed], &edits);
        if let Err(e) = load_str(&text, Path::new("m.ron"), "m") {
            // An error names a position inside the file, or none.
            prop_assert!(e.line <= text.lines().count() + 1, "{e}");
        }
    }

    #[test]
    fn random_clause_text_never_panics(s in "[A-Za-z0-9_(),<>=!:&'\\\\ ∧¬\\-/\"]{0,60}") {
        let _ = parse_clause(&s);
        let _ = parse_term(&s);
        let _ = parse_literal(&s);
        let _ = parse_signature(&s);
    }
}

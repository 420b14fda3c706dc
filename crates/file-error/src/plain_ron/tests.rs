//! The plain reader against `ron`: the same value wherever the plain reader gives one,
//! on texts `ron` writes, texts written by hand, and random changes to both.

use super::*;
use serde::{Deserialize, Serialize};

#[derive(Deserialize, Serialize, Debug)]
struct Doc {
    name: String,
    items: Vec<Item>,
    pairs: Vec<(String, String)>,
    #[serde(default)]
    flags: Vec<bool>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    maybe: Option<f64>,
    count: u32,
    delta: i64,
}

#[derive(Deserialize, Serialize, Debug)]
struct Item {
    x: f64,
    y: f64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    c: Option<f64>,
}

/// `ron`'s reading of `text`, as the value's debug text (`-0.0` and `0.0` apart).
fn by_ron(text: &str) -> Option<String> {
    ron::Options::default()
        .from_str::<Doc>(text)
        .ok()
        .map(|d| format!("{d:?}"))
}

fn by_plain(text: &str) -> Option<String> {
    from_str::<Doc>(text).map(|d| format!("{d:?}"))
}

/// A small generator of numbers, deterministic.
struct Lcg(u64);

impl Lcg {
    fn next(&mut self) -> u64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        self.0 >> 33
    }

    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
}

fn random_doc(r: &mut Lcg) -> Doc {
    let number = |r: &mut Lcg| {
        let k = r.below(6);
        let v = (r.next() as f64 - 2f64.powi(30)) / 10f64.powi(k as i32);
        if k == 5 { v * 1e-300 } else { v }
    };
    Doc {
        name: format!("n{}", r.next()),
        items: (0..r.below(5))
            .map(|_| Item {
                x: number(r),
                y: -0.0,
                c: (r.below(2) == 0).then(|| number(r)),
            })
            .collect(),
        pairs: (0..r.below(4))
            .map(|i| (format!("a{i}"), "b c".to_owned()))
            .collect(),
        flags: (0..r.below(3)).map(|i| i % 2 == 0).collect(),
        maybe: (r.below(2) == 0).then(|| number(r)),
        count: r.next() as u32,
        delta: -(r.next() as i64),
    }
}

const BY_HAND: &[&str] = &[
    "(name: \"a\", items: [], pairs: [], count: 0, delta: 0)",
    "( // a comment\n name: \"a\" /* a /* nested */ block */, items: [(x: 1, y: 2e3, c: Some(4.5),),],\n pairs: [(\"p\", \"q\",)], flags: [true, false,], maybe: None, count: 7, delta: -3, )\n// the end",
    "(name:\"a\",items:[(x:-0.5,y:1E-2)],pairs:[],maybe:Some( 2 , ),count:1,delta:-0)",
    "(name: \"é ü\", items: [], pairs: [], count: 4294967295, delta: -9223372036854775808)",
    // Not plain (read by `ron` alone), or not RON.
    "(name: \"a\\\"b\", items: [], pairs: [], count: 0, delta: 0)",
    "Doc(name: \"a\", items: [], pairs: [], count: 0, delta: 0)",
    "(name: r\"a\", items: [], pairs: [], count: 0, delta: 0)",
    "(name: \"a\", items: [(x: 1_0, y: +1)], pairs: [], count: 0x10, delta: 0)",
    "(name: \"a\", items: [(x: inf, y: NaN)], pairs: [], count: 0, delta: 0)",
    "(name: \"a\", items: [(x: 1.0f64, y: 1)], pairs: [], count: 0, delta: 0)",
    "#![enable(implicit_some)]\n(name: \"a\", items: [], pairs: [], maybe: 1.0, count: 0, delta: 0)",
    "(name: \"a\", items: [], pairs: [], count: 0, delta: 0, other: [1, 2])",
    "(name: \"a\", items: [], pairs: [], count: 0, delta: 0) trailing",
    "(name: \"a\", items: [], pairs: [], count: 4294967296, delta: 0)",
    "(name: \"a\", items: [], pairs: [], count: 00, delta: 0)",
    "(name: \"a\", items: [(x: 1., y: .5)], pairs: [], count: 0, delta: 0)",
    "(name: \"a\" items: [], pairs: [], count: 0, delta: 0)",
    "(name: \"a\", name: \"b\", items: [], pairs: [], count: 0, delta: 0)",
    "(name: \"a\", items: [], pairs: [(\"a\", \"b\", \"c\")], count: 0, delta: 0)",
    "(name: \"a\", items: [], pairs: [], count: 0, delta: 0 /* open",
];

fn corpus() -> Vec<String> {
    let mut r = Lcg(7);
    let mut texts: Vec<String> = BY_HAND.iter().map(|s| s.to_string()).collect();
    for i in 0..40 {
        let doc = random_doc(&mut r);
        texts.push(if i % 2 == 0 {
            ron::ser::to_string_pretty(&doc, ron::ser::PrettyConfig::default()).unwrap()
        } else {
            ron::to_string(&doc).unwrap()
        });
    }
    texts
}

#[test]
fn the_plain_reader_reads_what_ron_writes_as_ron_reads_it() {
    for text in corpus().iter().skip(BY_HAND.len()) {
        let plain = by_plain(text);
        assert!(plain.is_some(), "not read: {text}");
        assert_eq!(plain, by_ron(text), "{text}");
    }
}

#[test]
fn texts_by_hand_are_read_as_ron_reads_them_or_left_to_it() {
    let read: Vec<bool> = BY_HAND.iter().map(|t| by_plain(t).is_some()).collect();
    // The first four are plain; the others are not, or are no document at all.
    assert_eq!(read.iter().filter(|&&r| r).count(), 4, "{read:?}");
    assert!(read[..4].iter().all(|&r| r));
    for text in BY_HAND {
        if let Some(v) = by_plain(text) {
            assert_eq!(Some(v), by_ron(text), "{text}");
        }
    }
}

#[test]
fn a_changed_text_the_plain_reader_takes_is_one_ron_reads_the_same() {
    // Random deletions, insertions and repeats of the syntax's characters: wherever the
    // plain reader gives a value, `ron` gives the same one.
    const PIECES: &[&str] = &[
        "(", ")", "[", "]", ",", ":", "\"", "-", ".", "e", "0", "5", " ", "\n", "/", "*", "//",
        "/*", "*/", "Some(", "None", "true", "x", "_", "+", "\\", "#", "r", "f64", "é",
    ];
    let mut r = Lcg(11);
    let (mut taken, mut tried) = (0, 0);
    for text in corpus() {
        for _ in 0..150 {
            let mut t = text.clone();
            for _ in 0..1 + r.below(3) {
                let at = r.below(t.len() + 1);
                let at = (0..=at).rev().find(|&i| t.is_char_boundary(i)).unwrap();
                match r.below(3) {
                    0 if at < t.len() => {
                        let end = (at + 1..=t.len()).find(|&i| t.is_char_boundary(i)).unwrap();
                        t.replace_range(at..end, "");
                    }
                    1 => t.insert_str(at, PIECES[r.below(PIECES.len())]),
                    _ => {
                        let end = (at..=t.len().min(at + 8))
                            .rev()
                            .find(|&i| t.is_char_boundary(i))
                            .unwrap();
                        let piece = t[at..end].to_owned();
                        t.insert_str(at, &piece);
                    }
                }
            }
            tried += 1;
            if let Some(v) = by_plain(&t) {
                taken += 1;
                assert_eq!(Some(v), by_ron(&t), "{t}");
            }
        }
    }
    assert!(taken > tried / 20, "{taken} of {tried} changed texts read");
}

#[test]
fn nesting_past_rons_limit_is_left_to_ron() {
    // A recursive type nested deeper than `ron`'s limit: the plain reader gives up (no
    // stack overflow, no value `ron` would refuse), and `ron` reports its error.
    #[derive(Deserialize, Debug)]
    struct Tree {
        #[allow(dead_code)]
        kids: Vec<Tree>,
    }
    let deep = |n: usize| "(kids: [".repeat(n) + &"])".repeat(n);
    for n in [1, 20, 32, 33, 34, 64, 100_000] {
        let by_ron = ron::Options::default().from_str::<Tree>(&deep(n)).ok();
        let plain = from_str::<Tree>(&deep(n));
        assert!(plain.is_none() || by_ron.is_some(), "{n} levels");
        assert_eq!(plain.is_some(), n <= 32, "{n} levels");
    }
}

//! The transitive closure of a residue's orderings, as a bit matrix whose changes are
//! saved to be undone.

use ec_logic::TimePoint;

/// The transitive closure of the orderings, as bits: row `t` holds the time points before
/// `t` (`START` and `END` are left out: they are before and after everything). An
/// ordering's changes to it are saved, to be undone.
///
/// Rows of the points before (not after) make the usual ordering cheap: a plan built
/// forward orders a new point after earlier ones, and a point nothing is after yet gets
/// one row, the earlier point's, rather than one bit in every earlier point's row.
#[derive(Clone, Debug)]
pub(super) struct Closure {
    /// Words per row.
    words: usize,
    bits: Vec<u64>,
    /// `(row, word in the row, old value)` of each word changed, in order (by row and
    /// word, not by place in `bits`, so that widening the rows leaves them as they are).
    saved: Vec<(u32, u32, u64)>,
    /// The words of the later point's row that are not zero (by their place in the
    /// row), while it is added to the others.
    scratch: Vec<(usize, u64)>,
}

impl Default for Closure {
    fn default() -> Self {
        Closure {
            words: 1,
            bits: Vec::new(),
            saved: Vec::new(),
            scratch: Vec::new(),
        }
    }
}

impl Closure {
    /// An empty closure with room for `times` rows of one word and `log` saved words.
    pub(super) fn with_capacity(times: usize, log: usize) -> Closure {
        Closure {
            words: 1,
            bits: Vec::with_capacity(times),
            saved: Vec::with_capacity(log),
            scratch: Vec::with_capacity(1),
        }
    }

    /// Words per row.
    #[cfg(test)]
    pub(super) fn words(&self) -> usize {
        self.words
    }

    pub(super) fn rows(&self) -> usize {
        self.bits.len() / self.words
    }

    pub(super) fn clear(&mut self) {
        self.bits.clear();
        self.saved.clear();
    }

    /// A row for a new time point (before none).
    pub(super) fn push_row(&mut self) {
        let rows = self.rows() + 1;
        if rows > self.words * 64 {
            // Twice the words per row.
            let (old, new) = (self.words, self.words * 2);
            let mut bits = vec![0; (rows - 1) * new];
            for (i, &w) in self.bits.iter().enumerate() {
                bits[i / old * new + i % old] = w;
            }
            self.bits = bits;
            self.words = new;
        }
        self.bits.extend(std::iter::repeat_n(0, self.words));
    }

    pub(super) fn truncate(&mut self, rows: usize) {
        self.bits.truncate(rows * self.words);
    }

    /// Whether `b` is after `a`.
    pub(super) fn get(&self, a: TimePoint, b: TimePoint) -> bool {
        let (a, b) = (a.0 as usize, b.0 as usize);
        self.bits[b * self.words + a / 64] >> (a % 64) & 1 == 1
    }

    /// Adds `a < b` (no cycle: `b` is not before `a`): every point at or after `b` gets
    /// `a` and the points before it; `b_is_last` says that no point is after `b` (then
    /// only `b`'s row changes, and the rows are not scanned for it). Returns how many
    /// words it saved.
    pub(super) fn add(&mut self, a: TimePoint, b: TimePoint, b_is_last: bool) -> usize {
        let w = self.words;
        let (ai, b) = (a.0 as usize, b.0 as usize);
        let before = self.saved.len();
        if w == 1 {
            // Up to 64 time points (a small proof): a row is one word.
            let add = self.bits[ai] | 1 << ai;
            for (y, row) in self.bits.iter_mut().enumerate() {
                let old = *row;
                if (y == b || !b_is_last && old >> b & 1 == 1) && old | add != old {
                    self.saved.push((y as u32, 0, old));
                    *row = old | add;
                }
            }
            return self.saved.len() - before;
        }
        // The earlier point's row and its own bit, as its words that are not zero.
        self.scratch.clear();
        let row = &self.bits[ai * w..(ai + 1) * w];
        self.scratch.extend(
            row.iter()
                .enumerate()
                .map(|(k, &bits)| (k, bits | u64::from(k == ai / 64) << (ai % 64)))
                .filter(|&(_, bits)| bits != 0),
        );
        let rows = if b_is_last { b..b + 1 } else { 0..self.rows() };
        for y in rows {
            if y != b && self.bits[y * w + b / 64] >> (b % 64) & 1 == 0 {
                continue;
            }
            for &(k, add) in &self.scratch {
                let i = y * w + k;
                let old = self.bits[i];
                if old | add != old {
                    self.saved.push((y as u32, k as u32, old));
                    self.bits[i] = old | add;
                }
            }
        }
        self.saved.len() - before
    }

    /// Undoes the last `count` saved words.
    pub(super) fn undo(&mut self, count: usize) {
        for _ in 0..count {
            let (row, word, old) = self.saved.pop().expect("a saved word");
            self.bits[row as usize * self.words + word as usize] = old;
        }
    }
}

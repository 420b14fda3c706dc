//! [`Lists`]: many short lists — each element's members, neighbours, children, each node's
//! edges — in one vector, so that a world of 10⁵ nodes is a handful of allocations
//! rather than several per node.

use std::ops::Index;

/// Lists numbered `0..len()`, stored one after the other: list `i` is
/// `items[starts[i]..starts[i + 1]]`. Indexing gives a slice.
#[derive(Clone, Debug, PartialEq)]
pub struct Lists<T> {
    starts: Vec<u32>,
    items: Vec<T>,
}

impl<T> Default for Lists<T> {
    fn default() -> Self {
        Lists {
            starts: vec![0],
            items: Vec::new(),
        }
    }
}

impl<T> Lists<T> {
    /// Number of lists.
    pub fn len(&self) -> usize {
        self.starts.len() - 1
    }

    /// Whether there is no list.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The lists in order.
    pub fn iter(&self) -> impl ExactSizeIterator<Item = &[T]> + '_ {
        self.starts
            .windows(2)
            .map(|w| &self.items[w[0] as usize..w[1] as usize])
    }

    /// No list yet, room for `lists` lists of `items` items in all.
    pub fn with_capacity(lists: usize, items: usize) -> Lists<T> {
        let mut starts = Vec::with_capacity(lists + 1);
        starts.push(0);
        Lists {
            starts,
            items: Vec::with_capacity(items),
        }
    }

    /// Appends a list.
    pub fn push(&mut self, list: impl IntoIterator<Item = T>) {
        self.items.extend(list);
        self.starts
            .push(u32::try_from(self.items.len()).expect("fewer than 2^32 items"));
    }

    /// `count` lists with their items given as `(list, item)` pairs, each list's items in
    /// the order of the pairs.
    pub fn from_pairs(count: usize, pairs: &[(u32, T)]) -> Lists<T>
    where
        T: Copy + Default,
    {
        let mut starts = vec![0u32; count + 1];
        for &(l, _) in pairs {
            starts[l as usize + 1] += 1;
        }
        for i in 0..count {
            starts[i + 1] += starts[i];
        }
        let mut next = starts.clone();
        let mut items = vec![T::default(); pairs.len()];
        for &(l, item) in pairs {
            items[next[l as usize] as usize] = item;
            next[l as usize] += 1;
        }
        Lists { starts, items }
    }
}

impl Lists<u32> {
    /// `count` lists, list `i` holding `i` alone.
    pub fn singletons(count: usize) -> Lists<u32> {
        let count = u32::try_from(count).expect("fewer than 2^32 items");
        Lists {
            starts: (0..=count).collect(),
            items: (0..count).collect(),
        }
    }

    /// The lists of a grouping: list `g` holds the `i` with `group_of[i] == g`, ascending.
    pub fn grouped(group_of: &[u32], count: usize) -> Lists<u32> {
        let pairs: Vec<(u32, u32)> = group_of
            .iter()
            .enumerate()
            .map(|(i, &g)| (g, i as u32))
            .collect();
        Lists::from_pairs(count, &pairs)
    }
}

impl<T> Index<usize> for Lists<T> {
    type Output = [T];

    fn index(&self, i: usize) -> &[T] {
        &self.items[self.starts[i] as usize..self.starts[i + 1] as usize]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lists_keep_their_items_in_order() {
        let mut l = Lists::default();
        assert!(l.is_empty());
        l.push([3u32, 1]);
        l.push([]);
        l.push([7]);
        assert_eq!(l.len(), 3);
        assert_eq!((&l[0], &l[1], &l[2]), (&[3, 1][..], &[][..], &[7][..]));
        assert_eq!(l.iter().map(<[u32]>::len).collect::<Vec<_>>(), [2, 0, 1]);
        assert_eq!(Lists::singletons(3), Lists::grouped(&[0, 1, 2], 3));
        let g = Lists::grouped(&[2, 0, 2, 1, 0], 4);
        let want: [&[u32]; 4] = [&[1, 4], &[3], &[0, 2], &[]];
        assert_eq!(g.iter().collect::<Vec<_>>(), want);
        assert_eq!(
            g,
            Lists::from_pairs(4, &[(0, 1), (2, 0), (2, 2), (0, 4), (1, 3)])
        );
    }
}

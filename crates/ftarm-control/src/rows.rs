//! A run's series: rows of one width (a joint vector per tick), stored flat so that recording
//! a tick allocates nothing (the buffer grows by doubling) and the series hands itself to numpy
//! as one block.

use std::ops::Index;

#[derive(Clone, Debug, Default, PartialEq)]
pub struct Rows {
    data: Vec<f64>,
    width: usize,
}

impl Rows {
    /// An empty series of rows of `width` values, with room for `rows` of them.
    pub fn with_capacity(width: usize, rows: usize) -> Rows {
        Rows {
            data: Vec::with_capacity(width * rows),
            width,
        }
    }

    /// Append a row (of the series' width).
    pub fn push(&mut self, row: &[f64]) {
        debug_assert_eq!(row.len(), self.width);
        self.data.extend_from_slice(row);
    }

    pub fn width(&self) -> usize {
        self.width
    }

    /// How many rows.
    pub fn len(&self) -> usize {
        self.data.len().checked_div(self.width).unwrap_or(0)
    }

    pub fn is_empty(&self) -> bool {
        self.data.is_empty()
    }

    /// The rows in order.
    pub fn iter(&self) -> impl Iterator<Item = &[f64]> {
        self.data.chunks_exact(self.width.max(1))
    }

    /// All values, row after row.
    pub fn as_flat(&self) -> &[f64] {
        &self.data
    }
}

impl Index<usize> for Rows {
    type Output = [f64];
    fn index(&self, k: usize) -> &[f64] {
        &self.data[k * self.width..(k + 1) * self.width]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rows_come_back_as_pushed() {
        let mut r = Rows::with_capacity(3, 1);
        assert!(r.is_empty() && r.iter().next().is_none());
        assert_eq!(r.len(), 0);
        r.push(&[1.0, 2.0, 3.0]);
        r.push(&[4.0, 5.0, 6.0]);
        assert_eq!(r.len(), 2);
        assert_eq!(&r[1], &[4.0, 5.0, 6.0]);
        assert_eq!(r.iter().map(|x| x[0]).collect::<Vec<_>>(), vec![1.0, 4.0]);
        assert_eq!(r.as_flat(), &[1.0, 2.0, 3.0, 4.0, 5.0, 6.0]);
    }
}

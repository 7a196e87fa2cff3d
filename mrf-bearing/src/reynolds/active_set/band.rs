//! Band L D L^T of two halves that share a separator block: both halves
//! eliminated in one loop (two independent chains of pivots), then the
//! separator, then the substitutions the same way round.

/// One half's band system: column r of the factor (its pivot, then the
/// `band` entries below it) at `factor[r * (band + 1)..]`, then `band`
/// columns of padding (zero), so that every column's window has the same
/// length; the right-hand side, padded alike, becomes the solution.
#[derive(Default)]
pub(super) struct System {
    /// The film's columns of the blocks, in elimination order (a
    /// separator last).
    pub(super) columns: Vec<usize>,
    pub(super) factor: Vec<f64>,
    pub(super) rhs: Vec<f64>,
    inverse_pivot: Vec<f64>,
}

impl System {
    /// Zeroes the system for `n` unknowns and a band of `band`.
    pub(super) fn reset(&mut self, n: usize, band: usize) {
        let stride = band + 1;
        self.factor.clear();
        self.factor.resize((n + band) * stride, 0.0);
        self.rhs.clear();
        self.rhs.resize(n + band, 0.0);
        self.inverse_pivot.clear();
        self.inverse_pivot.resize(n, 0.0);
    }

    fn unknowns(&self) -> usize {
        self.inverse_pivot.len()
    }
}

/// Solves the two halves and the `separator` unknowns they share (the
/// last of each; 0: the second half is empty and the first stands alone)
/// into their `rhs`; false if a pivot is not positive. The band is a
/// constant (the loops unrolled, in registers) where it is one of the
/// grids of `bench --bearing` (half a column: 3, 5, 10, 15; a folded
/// ring's 6, 10, 20, 30); others run with their own (`B` = 0).
pub(super) fn solve_halves(halves: &mut [System; 2], separator: usize, band: usize) -> bool {
    match band {
        3 => solve::<3>(halves, separator, band),
        5 => solve::<5>(halves, separator, band),
        6 => solve::<6>(halves, separator, band),
        10 => solve::<10>(halves, separator, band),
        15 => solve::<15>(halves, separator, band),
        20 => solve::<20>(halves, separator, band),
        30 => solve::<30>(halves, separator, band),
        _ => solve::<0>(halves, separator, band),
    }
}

#[inline(always)]
fn solve<const B: usize>(halves: &mut [System; 2], separator: usize, band: usize) -> bool {
    let band = if B == 0 { band } else { B };
    let [a, b] = halves;
    // Unknowns before the separator in each half.
    let own = [
        a.unknowns() - separator,
        b.unknowns().saturating_sub(separator),
    ];
    for k in 0..own[0].max(own[1]) {
        if k < own[0] && !eliminate::<B>(&mut a.factor, &mut a.inverse_pivot, k, band) {
            return false;
        }
        if k < own[1] && !eliminate::<B>(&mut b.factor, &mut b.inverse_pivot, k, band) {
            return false;
        }
    }
    let stride = band + 1;
    if separator > 0 {
        // The separator's block: its own equations (first half) less both
        // halves' updates.
        let (from, to) = (own[1] * stride, own[0] * stride);
        let updates = &b.factor[from..from + separator * stride];
        for (t, u) in a.factor[to..to + separator * stride]
            .iter_mut()
            .zip(updates)
        {
            *t += u;
        }
    }
    for k in own[0]..own[0] + separator {
        if !eliminate::<B>(&mut a.factor, &mut a.inverse_pivot, k, band) {
            return false;
        }
    }
    for k in 0..own[0].max(own[1]) {
        if k < own[0] {
            forward::<B>(&a.factor, &mut a.rhs, k, band);
        }
        if k < own[1] {
            forward::<B>(&b.factor, &mut b.rhs, k, band);
        }
    }
    if separator > 0 {
        let (from, to) = (own[1], own[0]);
        for s in 0..separator {
            a.rhs[to + s] += b.rhs[from + s];
        }
    }
    for k in own[0]..own[0] + separator {
        forward::<B>(&a.factor, &mut a.rhs, k, band);
    }
    for k in (own[0]..own[0] + separator).rev() {
        backward::<B>(&a.factor, &a.inverse_pivot, &mut a.rhs, k, band);
    }
    if separator > 0 {
        let (solved, to) = (own[0], own[1]);
        b.rhs[to..to + separator].copy_from_slice(&a.rhs[solved..solved + separator]);
    }
    for k in (0..own[0].max(own[1])).rev() {
        if k < own[0] {
            backward::<B>(&a.factor, &a.inverse_pivot, &mut a.rhs, k, band);
        }
        if k < own[1] {
            backward::<B>(&b.factor, &b.inverse_pivot, &mut b.rhs, k, band);
        }
    }
    true
}

/// Column k of a right-looking L D L^T: subtract its outer product over
/// its pivot from the `band` columns after it, then keep it divided by the
/// pivot (L); `inverse_pivot[k]` gets 1 / D_kk. `B`, when not 0, is `band`
/// known at compile time: the window then has a fixed length.
#[inline(always)]
fn eliminate<const B: usize>(
    factor: &mut [f64],
    inverse_pivot: &mut [f64],
    k: usize,
    band: usize,
) -> bool {
    let band = if B == 0 { band } else { B };
    let stride = band + 1;
    // Column k and the `band` columns it updates (padding at the end).
    let window = &mut factor[k * stride..(k + 1 + band) * stride];
    let pivot = window[0];
    if !(pivot > 0.0 && pivot.is_finite()) {
        return false;
    }
    let scale = 1.0 / pivot;
    inverse_pivot[k] = scale;
    let (column, later) = window.split_at_mut(stride);
    for c in 1..=band {
        let l_c = column[c] * scale;
        let target = &mut later[(c - 1) * stride..c * stride - c];
        if band <= 10 {
            // Indexed: a small fixed band unrolls whole, in registers
            // (60 x 11: 6.7 us a film against 7.4 with the slices).
            for q in c..=band {
                target[q - c] -= column[q] * l_c;
            }
        } else {
            // Slices: a wide band vectorizes (180 x 31: 147 us against 206).
            for (t, a) in target.iter_mut().zip(&column[c..]) {
                *t -= a * l_c;
            }
        }
    }
    for l in &mut column[1..] {
        *l *= scale;
    }
    true
}

/// Step k of L y = b.
#[inline(always)]
fn forward<const B: usize>(factor: &[f64], rhs: &mut [f64], k: usize, band: usize) {
    let band = if B == 0 { band } else { B };
    let stride = band + 1;
    let column = &factor[k * stride..(k + 1) * stride];
    let window = &mut rhs[k..k + stride];
    let y = window[0];
    for c in 1..=band {
        window[c] -= column[c] * y;
    }
}

/// Step k (downwards) of D L^T x = y.
#[inline(always)]
fn backward<const B: usize>(
    factor: &[f64],
    inverse_pivot: &[f64],
    rhs: &mut [f64],
    k: usize,
    band: usize,
) {
    let band = if B == 0 { band } else { B };
    let stride = band + 1;
    let column = &factor[k * stride..(k + 1) * stride];
    let window = &mut rhs[k..k + stride];
    // The unknowns solved longest ago first: only the last product waits
    // for the unknown just solved.
    let mut sum = 0.0;
    for c in (1..=band).rev() {
        sum += column[c] * window[c];
    }
    window[0] = window[0] * inverse_pivot[k] - sum;
}

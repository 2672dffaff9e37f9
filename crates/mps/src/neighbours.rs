//! Neighbour search: a uniform cell grid filled by counting sort, and a Verlet list with a
//! skin that is rebuilt only when some particle has moved more than half the skin.
//!
//! The grid spans the domain box, so a mostly empty domain costs one `u32` per cell and
//! nothing per empty neighbour visit beyond reading two offsets. The list holds, for every
//! non-dummy particle, all particles closer than `re_max + skin`; operators recompute the
//! distances from current positions, so the list stays exact while it is valid.

use crate::domain::Domain;
use crate::particles::Kind;
use crate::vector::Vect;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// Particles per parallel work item; fixed so that results do not depend on the thread count.
pub const CHUNK: usize = 128;

/// A uniform grid of cells no smaller than the search radius, filled by counting sort.
#[derive(Clone, Debug)]
pub struct CellGrid<const D: usize> {
    origin: [f64; D],
    cell_size: [f64; D],
    dims: [usize; D],
    periodic: [bool; D],
    /// `cell_start[c]..cell_start[c + 1]` indexes `sorted` for cell `c`.
    cell_start: Vec<u32>,
    /// Particle indices ordered by cell.
    sorted: Vec<u32>,
    /// Their positions in the same order, so that a search reads them contiguously.
    sorted_position: Vec<Vect<D>>,
    cell_of: Vec<u32>,
}

impl<const D: usize> Default for CellGrid<D> {
    fn default() -> Self {
        Self {
            origin: [0.0; D],
            cell_size: [1.0; D],
            dims: [1; D],
            periodic: [false; D],
            cell_start: Vec::new(),
            sorted: Vec::new(),
            sorted_position: Vec::new(),
            cell_of: Vec::new(),
        }
    }
}

impl<const D: usize> CellGrid<D> {
    fn configure(&mut self, domain: &Domain<D>, radius: f64) {
        for a in 0..D {
            let extent = (domain.max[a] - domain.min[a]).max(radius);
            let n = ((extent / radius).floor() as usize).max(1);
            // Periodic axes need a whole number of cells so that wrapping covers the radius.
            let size = if domain.periodic[a] {
                extent / n as f64
            } else {
                radius
            };
            self.origin[a] = domain.min[a];
            self.cell_size[a] = size;
            self.dims[a] = if domain.periodic[a] {
                n
            } else {
                (extent / size).ceil() as usize + 1
            };
            self.periodic[a] = domain.periodic[a];
        }
    }

    fn coords(&self, p: &Vect<D>) -> [usize; D] {
        let mut c = [0usize; D];
        for a in 0..D {
            let k = ((p[a] - self.origin[a]) / self.cell_size[a]).floor();
            c[a] = (k.max(0.0) as usize).min(self.dims[a] - 1);
        }
        c
    }

    fn linear(&self, c: &[usize; D]) -> usize {
        let mut idx = 0;
        for a in (0..D).rev() {
            idx = idx * self.dims[a] + c[a];
        }
        idx
    }

    /// Counting sort of the particles into cells.
    fn fill(&mut self, positions: &[Vect<D>]) {
        let ncells: usize = self.dims.iter().product();
        let mut cell_of = std::mem::take(&mut self.cell_of);
        cell_of.clear();
        cell_of.extend(
            positions
                .iter()
                .map(|p| self.linear(&self.coords(p)) as u32),
        );
        self.cell_of = cell_of;
        self.cell_start.clear();
        self.cell_start.resize(ncells + 1, 0);
        for &c in &self.cell_of {
            self.cell_start[c as usize + 1] += 1;
        }
        for c in 0..ncells {
            self.cell_start[c + 1] += self.cell_start[c];
        }
        self.sorted.resize(positions.len(), 0);
        let mut cursor = self.cell_start.clone();
        for (i, &c) in self.cell_of.iter().enumerate() {
            let slot = &mut cursor[c as usize];
            self.sorted[*slot as usize] = i as u32;
            *slot += 1;
        }
        self.sorted_position.clear();
        self.sorted_position
            .extend(self.sorted.iter().map(|&i| positions[i as usize]));
    }

    /// Calls `f(j, x_j)` for every particle in the 3^D cells around `p`, cell by cell with
    /// the first axis fastest. Along a non-periodic first axis the three cells of a row are
    /// one contiguous run of the sorted particles, read in one pass.
    #[inline]
    fn for_each_near(&self, p: &Vect<D>, mut f: impl FnMut(u32, &Vect<D>)) {
        let c = self.coords(p);
        let mut visit = |first: usize, last: usize| {
            let (a, b) = (
                self.cell_start[first] as usize,
                self.cell_start[last + 1] as usize,
            );
            for (&j, x) in self.sorted[a..b].iter().zip(&self.sorted_position[a..b]) {
                f(j, x);
            }
        };
        let rows = 3usize.pow(D as u32 - 1);
        'rows: for s in 0..rows {
            let mut code = s;
            let mut nc = c;
            for (a, k) in nc.iter_mut().enumerate().skip(1) {
                let off = (code % 3) as isize - 1;
                code /= 3;
                match self.shifted(&c, a, off) {
                    Some(shifted) => *k = shifted,
                    None => continue 'rows,
                }
            }
            if self.periodic[0] {
                for off in -1..=1 {
                    if let Some(k) = self.shifted(&c, 0, off) {
                        nc[0] = k;
                        let cell = self.linear(&nc);
                        visit(cell, cell);
                    }
                }
            } else {
                nc[0] = c[0].saturating_sub(1);
                let first = self.linear(&nc);
                nc[0] = (c[0] + 1).min(self.dims[0] - 1);
                visit(first, self.linear(&nc));
            }
        }
    }

    /// The cell index along axis `a` of the neighbour cell at offset `off` (−1, 0 or 1) from
    /// cell `c`: wrapped along a periodic axis, none outside the grid (or where a periodic
    /// axis of fewer than three cells would visit a cell twice).
    #[inline]
    fn shifted(&self, c: &[usize; D], a: usize, off: isize) -> Option<usize> {
        let k = c[a] as isize + off;
        let n = self.dims[a] as isize;
        if self.periodic[a] {
            if n < 3 && off != 0 && (k.rem_euclid(n) as usize == c[a]) {
                return None;
            }
            Some(k.rem_euclid(n) as usize)
        } else if k < 0 || k >= n {
            None
        } else {
            Some(k as usize)
        }
    }

    /// Particle indices in cell order: the permutation that makes neighbours close in memory.
    pub fn cell_order(&self) -> &[u32] {
        &self.sorted
    }
}

/// The part of a [`Neighbours`] list a checkpoint keeps. A build is a function of the
/// positions it was given (the anchors), the kinds and the domain; the particles have not
/// been added, removed or reordered since (each of those invalidates the list), so the
/// anchors rebuild it entry for entry, and the entries' order fixes every sum's order.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ListState<const D: usize> {
    anchor: Vec<Vect<D>>,
    valid: bool,
    builds: u64,
}

/// A Verlet neighbour list in compressed-row form, with a second, shorter list for the
/// operators of the smaller radius (the number density's, where the Laplacian's is larger):
/// it holds, in the same order, the entries of the first that were within the smaller radius
/// plus the skin, so an operator sees the same neighbours in the same order from either.
#[derive(Clone, Debug, Default)]
pub struct Neighbours<const D: usize> {
    radius: f64,
    /// The smaller radius plus the skin.
    inner_radius: f64,
    skin: f64,
    anchor: Vec<Vect<D>>,
    start: Vec<u32>,
    list: Vec<u32>,
    inner_start: Vec<u32>,
    inner_list: Vec<u32>,
    grid: CellGrid<D>,
    /// Each work item's counts and entries of both lists, kept between builds so that a
    /// build allocates nothing once they have grown (docs/performance.md).
    parts: Vec<[Part; 2]>,
    valid: bool,
    builds: u64,
}

/// One work item's share of a list: its particles' neighbour counts and their entries.
#[derive(Clone, Debug, Default)]
struct Part {
    counts: Vec<u32>,
    entries: Vec<u32>,
}

impl<const D: usize> Neighbours<D> {
    /// A list for operators of radius at most `re_max`, with `skin` of slack (m), and a
    /// shorter one for those of radius at most `re_min`.
    pub fn new(re_min: f64, re_max: f64, skin: f64) -> Self {
        Self {
            radius: re_max + skin,
            inner_radius: re_min.min(re_max) + skin,
            skin,
            ..Default::default()
        }
    }

    /// Indices of the neighbours of `i` (all particles within the list radius at the last
    /// build; empty for dummy particles).
    #[inline(always)]
    pub fn of(&self, i: usize) -> &[u32] {
        &self.list[self.start[i] as usize..self.start[i + 1] as usize]
    }

    /// Whether the shorter list is kept: only when the smaller radius is smaller.
    fn has_inner(&self) -> bool {
        self.inner_radius < self.radius
    }

    /// The listed neighbours of `i` that may lie within `re`: the shorter list when `re` is
    /// at most the smaller radius, else the whole list; both in the same order.
    #[inline(always)]
    pub fn within(&self, i: usize, re: f64) -> &[u32] {
        if self.has_inner() && re + self.skin <= self.inner_radius {
            &self.inner_list[self.inner_start[i] as usize..self.inner_start[i + 1] as usize]
        } else {
            self.of(i)
        }
    }

    /// What a checkpoint keeps of the list ([`ListState`]).
    pub fn state(&self) -> ListState<D> {
        ListState {
            anchor: self.anchor.clone(),
            valid: self.valid,
            builds: self.builds,
        }
    }

    /// Restores a list from its [`ListState`]: a valid one is rebuilt from its anchors, which
    /// gives the same entries in the same order as the build that set them.
    pub fn restore(&mut self, domain: &Domain<D>, kinds: &[Kind], state: ListState<D>) {
        if state.valid && state.anchor.len() == kinds.len() {
            self.build(domain, &state.anchor, kinds);
        } else {
            self.anchor = state.anchor;
            self.valid = false;
        }
        self.builds = state.builds;
    }

    /// How many times the list has been rebuilt.
    pub fn builds(&self) -> u64 {
        self.builds
    }

    /// Total stored neighbour entries.
    pub fn entries(&self) -> usize {
        self.list.len()
    }

    /// Forces a rebuild at the next [`Neighbours::ensure`] (after particles were added,
    /// removed or reordered).
    pub fn invalidate(&mut self) {
        self.valid = false;
    }

    /// Rebuilds the list if it is invalid or some particle moved more than half the skin.
    /// Returns whether it rebuilt.
    pub fn ensure(&mut self, domain: &Domain<D>, positions: &[Vect<D>], kinds: &[Kind]) -> bool {
        if self.valid && self.anchor.len() == positions.len() {
            let half = 0.5 * self.skin;
            let moved = positions
                .par_iter()
                .zip(self.anchor.par_iter())
                .with_min_len(CHUNK)
                .any(|(p, a)| domain.delta(a, p).norm_squared() > half * half);
            if !moved {
                return false;
            }
        }
        self.build(domain, positions, kinds);
        true
    }

    fn build(&mut self, domain: &Domain<D>, positions: &[Vect<D>], kinds: &[Kind]) {
        self.grid.configure(domain, self.radius);
        self.grid.fill(positions);
        let (r2, inner2) = (
            self.radius * self.radius,
            self.inner_radius * self.inner_radius,
        );
        let inner_kept = self.has_inner();
        let grid = &self.grid;
        let n = positions.len();
        self.parts.resize_with(n.div_ceil(CHUNK), Default::default);
        self.parts
            .par_iter_mut()
            .enumerate()
            .for_each(|(c, [all, inner])| {
                for part in [&mut *all, &mut *inner] {
                    part.counts.clear();
                    part.entries.clear();
                }
                for i in c * CHUNK..((c + 1) * CHUNK).min(n) {
                    let before = (all.entries.len(), inner.entries.len());
                    if kinds[i] != Kind::Dummy {
                        let pi = &positions[i];
                        grid.for_each_near(pi, |j, xj| {
                            let d2 = domain.delta(pi, xj).norm_squared();
                            if j as usize != i && d2 < r2 {
                                all.entries.push(j);
                                if inner_kept && d2 < inner2 {
                                    inner.entries.push(j);
                                }
                            }
                        });
                    }
                    all.counts.push((all.entries.len() - before.0) as u32);
                    inner.counts.push((inner.entries.len() - before.1) as u32);
                }
            });
        // The parts are joined in parallel, each into its own slice at its offset, so the
        // join costs no serial copy and each part stays in its thread's cache.
        let parts = &self.parts;
        for (k, (start, list)) in [
            (&mut self.start, &mut self.list),
            (&mut self.inner_start, &mut self.inner_list),
        ]
        .into_iter()
        .enumerate()
        {
            start.clear();
            start.resize(n + 1, 0);
            list.clear();
            list.resize(parts.iter().map(|p| p[k].entries.len()).sum(), 0);
            // Each part's slice of the list, and the entries before it.
            let mut pieces = Vec::with_capacity(parts.len());
            let (mut rest, mut offset) = (list.as_mut_slice(), 0u32);
            for part in parts {
                let len = part[k].entries.len();
                let (piece, tail) = rest.split_at_mut(len);
                pieces.push((piece, offset));
                offset += len as u32;
                rest = tail;
            }
            start[1..]
                .par_chunks_mut(CHUNK)
                .zip(pieces)
                .zip(parts)
                .for_each(|((starts, (piece, offset)), part)| {
                    let Part { counts, entries } = &part[k];
                    piece.copy_from_slice(entries);
                    let mut end = offset;
                    for (s, c) in starts.iter_mut().zip(counts) {
                        end += c;
                        *s = end;
                    }
                });
        }
        self.anchor.clear();
        self.anchor.extend_from_slice(positions);
        self.valid = true;
        self.builds += 1;
    }

    /// The cell order of the last build (see [`CellGrid::cell_order`]).
    pub fn cell_order(&self) -> &[u32] {
        self.grid.cell_order()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn brute_force(domain: &Domain<2>, pos: &[Vect<2>], r: f64, i: usize) -> Vec<u32> {
        (0..pos.len())
            .filter(|&j| j != i && domain.delta(&pos[i], &pos[j]).norm() < r)
            .map(|j| j as u32)
            .collect()
    }

    #[test]
    fn list_matches_brute_force_also_across_periodic_axis() {
        let mut domain = Domain::<2>::new(Vect::<2>::new(0.0, 0.0), Vect::<2>::new(1.0, 0.5));
        domain.periodic[0] = true;
        // A deterministic scatter of points.
        let pos: Vec<Vect<2>> = (0..400)
            .map(|k| {
                let x = ((k * 7919) % 1000) as f64 / 1000.0;
                let y = ((k * 104729) % 500) as f64 / 1000.0;
                Vect::<2>::new(x, y)
            })
            .collect();
        let kinds = vec![Kind::Fluid; pos.len()];
        let mut n = Neighbours::<2>::new(0.05, 0.08, 0.02);
        assert!(n.ensure(&domain, &pos, &kinds));
        for i in 0..pos.len() {
            let mut got = n.of(i).to_vec();
            got.sort_unstable();
            assert_eq!(got, brute_force(&domain, &pos, 0.1, i), "particle {i}");
            // The shorter list is the longer one's entries within 0.07, in the same order.
            let inner: Vec<u32> = n
                .of(i)
                .iter()
                .copied()
                .filter(|&j| domain.delta(&pos[i], &pos[j as usize]).norm() < 0.07)
                .collect();
            assert_eq!(n.within(i, 0.05), inner.as_slice(), "particle {i}");
            assert_eq!(n.within(i, 0.06), n.of(i), "particle {i}");
        }
        // With equal radii no shorter list is kept, and every operator walks the whole one.
        let mut same = Neighbours::<2>::new(0.08, 0.08, 0.02);
        same.ensure(&domain, &pos, &kinds);
        assert!(same.inner_list.is_empty());
        assert_eq!(same.within(7, 0.08), same.of(7));
        // Unmoved particles keep the list.
        assert!(!n.ensure(&domain, &pos, &kinds));
    }
}

//! A team of the pool's threads that stays together through a whole solve, meeting at spin
//! barriers, instead of one fork–join a vector operation: on a few thousand unknowns a
//! conjugate-gradient iteration is some ten microseconds, about what rayon takes to hand out
//! and gather three parallel loops, and each member keeps its own rows in its own cache.
//!
//! Written by hand because rayon has no barrier, and a barrier among jobs of a work-stealing
//! pool deadlocks when two teams each hold a thread the other waits for. Here a team is only
//! those threads that join within [`JOIN_WAIT`]; a late one finds the team closed and leaves,
//! so a member waits only for members already inside the same solve.

use std::ops::Range;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::time::{Duration, Instant};

/// How long the first member waits for the others before it closes the team.
const JOIN_WAIT: Duration = Duration::from_micros(200);

/// Spins between two yields of a waiting member: a spin is some nanoseconds, and a yield
/// lets a member the scheduler took off its core come back when threads outnumber cores.
const SPINS_PER_YIELD: u32 = 4096;

/// The flag of [`Team::slots`] that closes the team; the bits below count the members.
const CLOSED: usize = 1 << (usize::BITS - 1);

/// A team's meeting state.
struct Team {
    /// Members who joined besides the first, and [`CLOSED`] once no one more may.
    slots: AtomicUsize,
    /// Arrivals at the current barrier.
    arrived: AtomicUsize,
    /// Barriers passed: a waiting member watches it change.
    generation: AtomicUsize,
    /// Set when a member panicked: the others then stop waiting for it, and panic too.
    poisoned: AtomicBool,
}

/// Marks the team poisoned if its member's body unwinds.
struct Unwinding<'a>(&'a Team);

impl Drop for Unwinding<'_> {
    fn drop(&mut self) {
        if std::thread::panicking() {
            self.0.poisoned.store(true, Ordering::Release);
        }
    }
}

/// What a member knows of its team: its index and the team's size.
#[derive(Clone, Copy)]
pub(super) struct Member<'a> {
    pub index: usize,
    pub size: usize,
    team: &'a Team,
}

impl Member<'_> {
    /// Waits until every member has arrived here: what each wrote before is then seen by all.
    pub fn barrier(&self) {
        if self.size == 1 {
            return;
        }
        let t = self.team;
        let generation = t.generation.load(Ordering::Acquire);
        if t.arrived.fetch_add(1, Ordering::AcqRel) + 1 == self.size {
            t.arrived.store(0, Ordering::Relaxed);
            t.generation.store(generation + 1, Ordering::Release);
        } else {
            wait_until(|| {
                assert!(
                    !t.poisoned.load(Ordering::Acquire),
                    "a team member panicked"
                );
                t.generation.load(Ordering::Acquire) != generation
            });
        }
    }

    /// This member's share of the items whose work adds up to `prefix` (`prefix[k]`: the
    /// work of the first k items): contiguous, the same for every barrier-separated phase so
    /// that each member's rows stay in its own cache, and as near an equal part of the work
    /// as whole items allow.
    pub fn share_of_work(&self, prefix: &[usize]) -> Range<usize> {
        let (items, total) = (prefix.len() - 1, prefix[prefix.len() - 1]);
        let cut = |m: usize| {
            if m == 0 {
                0
            } else if m == self.size {
                items
            } else {
                prefix
                    .partition_point(|&w| w * self.size < total * m)
                    .min(items)
            }
        };
        cut(self.index)..cut(self.index + 1)
    }
}

/// Spins, yielding now and then, until `done`.
fn wait_until(done: impl Fn() -> bool) {
    let mut spins = 0u32;
    while !done() {
        std::hint::spin_loop();
        spins += 1;
        if spins == SPINS_PER_YIELD {
            spins = 0;
            std::thread::yield_now();
        }
    }
}

/// Runs `body` on a team of at most `want` threads of the current pool (the caller first),
/// each given its [`Member`]: those that join within [`JOIN_WAIT`]. The team's size must not
/// change the result: `body` may use it to share work, never to order sums.
pub(super) fn run(want: usize, body: impl Fn(Member) + Sync) {
    let team = Team {
        slots: AtomicUsize::new(0),
        arrived: AtomicUsize::new(0),
        generation: AtomicUsize::new(0),
        poisoned: AtomicBool::new(false),
    };
    let want = want.clamp(1, rayon::current_num_threads());
    if want == 1 {
        return body(Member {
            index: 0,
            size: 1,
            team: &team,
        });
    }
    let (team, body) = (&team, &body);
    rayon::scope(|s| {
        for _ in 1..want {
            s.spawn(move |_| {
                if let Some(index) = join(&team.slots) {
                    wait_until(|| team.slots.load(Ordering::Acquire) & CLOSED != 0);
                    let size = (team.slots.load(Ordering::Acquire) & !CLOSED) + 1;
                    let _guard = Unwinding(team);
                    body(Member { index, size, team });
                }
            });
        }
        let start = Instant::now();
        wait_until(|| {
            team.slots.load(Ordering::Acquire) + 1 >= want || start.elapsed() >= JOIN_WAIT
        });
        let size = (team.slots.fetch_or(CLOSED, Ordering::AcqRel) & !CLOSED) + 1;
        let _guard = Unwinding(team);
        body(Member {
            index: 0,
            size,
            team,
        });
    });
}

/// Takes a place in a team that is still open: the member's index, or `None` if it closed.
fn join(slots: &AtomicUsize) -> Option<usize> {
    let mut seen = slots.load(Ordering::Acquire);
    loop {
        if seen & CLOSED != 0 {
            return None;
        }
        match slots.compare_exchange_weak(seen, seen + 1, Ordering::AcqRel, Ordering::Acquire) {
            Ok(_) => return Some(seen + 1),
            Err(now) => seen = now,
        }
    }
}

/// Slices of one vector that the members of a team write in turns: between two barriers each
/// member writes only the rows of its own share, and reads only rows no one writes then.
pub(super) struct Shared<'a> {
    ptr: *mut f64,
    len: usize,
    _life: std::marker::PhantomData<&'a mut [f64]>,
}

// SAFETY: the members' accesses are disjoint between barriers (see `Shared`), and the
// barriers order them (release/acquire).
unsafe impl Send for Shared<'_> {}
unsafe impl Sync for Shared<'_> {}

impl<'a> Shared<'a> {
    pub fn new(v: &'a mut [f64]) -> Self {
        Self {
            ptr: v.as_mut_ptr(),
            len: v.len(),
            _life: std::marker::PhantomData,
        }
    }

    /// The rows `r`, to write.
    ///
    /// # Safety
    /// No other member reads or writes these rows until the next barrier.
    #[allow(clippy::mut_from_ref)]
    pub unsafe fn rows(&self, r: Range<usize>) -> &mut [f64] {
        assert!(r.start <= r.end && r.end <= self.len);
        // SAFETY: in bounds (asserted); exclusive by the caller's promise.
        unsafe { std::slice::from_raw_parts_mut(self.ptr.add(r.start), r.end - r.start) }
    }

    /// The whole vector, to read.
    ///
    /// # Safety
    /// No member writes it until the next barrier.
    pub unsafe fn all(&self) -> &[f64] {
        // SAFETY: no writer until the next barrier, by the caller's promise.
        unsafe { std::slice::from_raw_parts(self.ptr, self.len) }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every member sees every other's writes after a barrier, over many rounds, and the
    /// shares cover the items once.
    #[test]
    fn members_see_each_others_rows_after_a_barrier() {
        let n = 1000;
        let mut v = vec![0.0; n];
        // Uneven work: the later items cost more.
        let work: Vec<usize> = (0..=n).map(|k| k * k).collect();
        let sums = std::sync::Mutex::new(Vec::new());
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(3)
            .build()
            .unwrap();
        // A team forms when the pool's threads are free to join: retried until it does.
        for _ in 0..100 {
            sums.lock().unwrap().clear();
            let shared = Shared::new(&mut v);
            pool.install(|| {
                run(4, |m| {
                    let mine = m.share_of_work(&work);
                    for round in 1..=200 {
                        // SAFETY: each member writes its own share, then all read after a barrier.
                        unsafe { shared.rows(mine.clone()) }
                            .iter_mut()
                            .for_each(|x| *x = round as f64);
                        m.barrier();
                        let total: f64 = unsafe { shared.all() }.iter().sum();
                        assert_eq!(total, (round * n) as f64, "member {}", m.index);
                        m.barrier();
                    }
                    sums.lock().unwrap().push((m.index, mine));
                })
            });
            if sums.lock().unwrap().len() > 1 {
                break;
            }
        }
        let mut shares = sums.into_inner().unwrap();
        shares.sort_by_key(|s| s.0);
        assert!(shares.len() > 1, "no team formed");
        assert_eq!(shares.first().unwrap().1.start, 0);
        assert_eq!(shares.last().unwrap().1.end, n);
        assert!(shares.windows(2).all(|w| w[0].1.end == w[1].1.start));
        assert!(v.iter().all(|&x| x == 200.0));
    }

    /// A member that panics makes the others panic at their next barrier instead of
    /// waiting for it for ever, and the panic reaches the caller.
    #[test]
    fn a_panicking_member_stops_the_team() {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(2)
            .build()
            .unwrap();
        let result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
            pool.install(|| {
                run(2, |m| {
                    if m.index + 1 == m.size {
                        panic!("the last member fails");
                    }
                    m.barrier();
                })
            })
        }));
        assert!(result.is_err());
    }
}

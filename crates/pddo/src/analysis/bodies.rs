//! The bodies of a painted lattice: its connected sets of points of one fluid (sharing a
//! lattice edge, across the period in a periodic direction), and how many points across each
//! is: the smaller of its longest run of points along a row and along a column (a disc of
//! diameter D: D; a half disc of radius R on a wall: R; a film: its thickness).

use crate::scene::Scene;

/// One connected body of one fluid on the painted lattice.
#[derive(Debug, Clone, PartialEq)]
pub struct Body {
    pub phase: u8,
    /// A lattice index (i, j) of one of its points.
    pub seed: [usize; 2],
    /// min(longest row run, longest column run).
    pub points_across: usize,
}

/// The bodies of the fluid lattice of `counts` points per direction, `phase` in row-major
/// order (y outer), as `MaterialPoints` stores its fluid points.
pub fn bodies(phase: &[u8], counts: [usize; 2], periodic: [bool; 2]) -> Vec<Body> {
    labelled(phase, counts, periodic).1
}

/// Each lattice point's body index, and the bodies.
pub fn labelled(phase: &[u8], counts: [usize; 2], periodic: [bool; 2]) -> (Vec<usize>, Vec<Body>) {
    let [nx, ny] = counts;
    let mut label = vec![usize::MAX; nx * ny];
    let mut bodies = Vec::new();
    let mut stack = Vec::new();
    let step = |k: usize, axis: usize, forward: bool| -> Option<usize> {
        let (i, j) = (k % nx, k / nx);
        let (c, n) = if axis == 0 { (i, nx) } else { (j, ny) };
        let c = match (forward, c) {
            (true, c) if c + 1 < n => c + 1,
            (true, _) if periodic[axis] => 0,
            (false, 0) if periodic[axis] => n - 1,
            (false, 0) | (true, _) => return None,
            (false, c) => c - 1,
        };
        Some(if axis == 0 { j * nx + c } else { c * nx + i })
    };
    for start in 0..nx * ny {
        if label[start] != usize::MAX {
            continue;
        }
        let id = bodies.len();
        label[start] = id;
        stack.push(start);
        while let Some(k) = stack.pop() {
            for (axis, forward) in [(0, true), (0, false), (1, true), (1, false)] {
                if let Some(m) = step(k, axis, forward) {
                    if label[m] == usize::MAX && phase[m] == phase[start] {
                        label[m] = id;
                        stack.push(m);
                    }
                }
            }
        }
        bodies.push(Body {
            phase: phase[start],
            seed: [start % nx, start / nx],
            points_across: 0,
        });
    }
    let longest_run = |lines: usize, length: usize, at: &dyn Fn(usize, usize) -> usize| {
        let mut longest = vec![0usize; bodies.len()];
        for line in 0..lines {
            let mut run = 0;
            for c in 0..length {
                let id = label[at(line, c)];
                let continues = c > 0 && label[at(line, c - 1)] == id;
                run = if continues { run + 1 } else { 1 };
                longest[id] = longest[id].max(run);
            }
        }
        longest
    };
    let rows = longest_run(ny, nx, &|j, i| j * nx + i);
    let columns = longest_run(nx, ny, &|i, j| j * nx + i);
    for (id, body) in bodies.iter_mut().enumerate() {
        body.points_across = rows[id].min(columns[id]);
    }
    (label, bodies)
}

/// The centre (m) of the lattice point `seed` of `scene`, and the last region that paints it
/// (None: the background fluid).
pub fn painted_at(scene: &Scene, seed: [usize; 2]) -> ([f64; 2], Option<usize>) {
    let dx = scene.domain.spacing;
    let x = [(seed[0] as f64 + 0.5) * dx, (seed[1] as f64 + 0.5) * dx];
    (x, scene.regions.iter().rposition(|r| r.shape.contains(x)))
}

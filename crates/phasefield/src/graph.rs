//! Ambrosio–Tortorelli on graphs: a signal per vertex restored by AT^{0,1}, u on the
//! vertices, v on the edges (low where the signal jumps).
//!
//! The graph is the 1-complex [`stokes_complex::Graph`] with its edge lengths ℓ (1 when none
//! are given), **in units of the mean edge length** as for meshes, so that ε and the
//! defaults do not depend on the length scale. Its stars are those of the segment dual,
//! ⋆₀(p) = ½ Σ_{e∋p} ℓₑ and ⋆₁(e) = 1/ℓₑ, and the functional is the crate's AT^{0,1}
//! (crate documentation):
//!
//! ```text
//! Σᵢ α⟨uᵢ − gᵢ, uᵢ − gᵢ⟩₀ + Σᵢ ⟨v·d₀uᵢ, v·d₀uᵢ⟩₁ + λε R(v) + λ/(4ε) ⟨1 − v, 1 − v⟩₁
//! ```
//!
//! where R(v) is the v-regularity of the crate's AT^{0,1} on a 1-complex: ⟨δ₁v, δ₁v⟩₀ where
//! the constant edge field is co-closed (a path oriented along itself with unit lengths),
//! otherwise its orientation-free form, the variance of v over each vertex's edges (equal
//! to it on such a path; see the crate documentation).
//!
//! **Defaults** ([`GraphOptions::default`]: α = 0.0075, λ = 0.0015, ε 2 → 0.25): chosen by
//! a sweep (α ∈ {0.1 … 0.005} × λ ∈ {0.3 … 0.001}, three seeds) on the two test problems of
//! tests/every_dimension.rs — a 2,000-vertex path in five constant pieces of 400 (jumps 0.2
//! to 0.4, σ = 0.1) and two 300-vertex random communities (σ = 0.15) — where the image
//! defaults (α = 0.1, λ = 0.01) reduce the RMS error only 3.5× and 3.8×. On the path a
//! vertex has 2 neighbours, not the 4 of a pixel, and 400 vertices to average over: a
//! smaller α smooths more, and the cut of a jump of 2σ costs less than the smoothing it
//! saves only for a small λ. Measured with the defaults: path RMS 6.5× lower (seeds 1, 2:
//! every jump edge v < 0.5, every other v > 0.5); communities 15× to 41×. Seed 3 of the
//! path cuts only 2 of its 4 jumps on the jump edge itself (RMS still 5.3× lower): with
//! σ = 0.1 noise a jump of 0.2–0.3 is located within a few vertices, not always on the
//! edge; λ ≥ 0.005 with α ≥ 0.01 (and λ ≤ 0.001) miss jumps outright or cut noise.
//!
//! A vertex on no edge has no dual cell (⋆₀ = 0) and no neighbour: it is refused
//! ([`PhaseFieldError::InvalidParameter`] naming it).

use crate::model::{Alpha, AtModel, Event, Report, Schedule, Variant};
use crate::synthetic::Rng;
use crate::{PhaseFieldError, SolverStrategy};
use stokes_complex::{EdgeLengths, Graph};
use stokes_dec::{Calculus, Dim1, Intrinsic};

/// The parameters of [`restore_graph`]; lengths in units of the mean edge length.
#[derive(Clone, Debug, PartialEq)]
pub struct GraphOptions {
    /// The fidelity weight α. Default [`GRAPH_ALPHA`] = 0.0075.
    pub alpha: f64,
    /// The schedule: λ default [`GRAPH_LAMBDA`] = 0.0015, ε `[2, 1, 0.5, 0.25]`, tolerance 1e-4, at most 10
    /// alternations per ε.
    pub schedule: Schedule,
    /// The linear solver. Default: the crate's default.
    pub solver: SolverStrategy,
}

/// The default α on graphs.
pub const GRAPH_ALPHA: f64 = 0.0075;
/// The default λ on graphs.
pub const GRAPH_LAMBDA: f64 = 0.0015;

impl Default for GraphOptions {
    fn default() -> Self {
        GraphOptions {
            alpha: GRAPH_ALPHA,
            schedule: Schedule {
                lambdas: vec![GRAPH_LAMBDA],
                ..Schedule::default()
            },
            solver: SolverStrategy::default(),
        }
    }
}

/// The result of [`restore_graph`].
#[derive(Clone, Debug, PartialEq)]
pub struct GraphRestoration {
    /// u per channel, one value per vertex.
    pub u: Vec<Vec<f64>>,
    /// v per edge, in input order.
    pub v: Vec<f64>,
    /// The run.
    pub report: Report,
    /// The mean edge length of the input, the length unit of the parameters.
    pub mean_edge_length: f64,
}

/// Restores `signal` (one vector per channel, one value per vertex) on `graph` with edge
/// `lengths` (one per edge, positive; `None`: all 1) by AT^{0,1} (module documentation).
///
/// # Errors
/// [`PhaseFieldError::InvalidParameter`] naming a vertex on no edge;
/// [`PhaseFieldError::Complex`] for lengths of the wrong count or not positive and finite;
/// the model's errors (data of the wrong length, a bad schedule, a solver failure).
pub fn restore_graph(
    graph: &Graph,
    lengths: Option<&[f64]>,
    signal: &[Vec<f64>],
    options: &GraphOptions,
    observer: impl FnMut(Event<'_>),
) -> Result<GraphRestoration, PhaseFieldError> {
    if let Some(&p) = graph.isolated_vertices().first() {
        return Err(PhaseFieldError::InvalidParameter {
            name: "graph",
            value: format!("vertex {p}"),
            reason: "is on no edge: AT on a graph needs every vertex on an edge",
        });
    }
    let ne = graph.edges().len();
    let raw = match lengths {
        Some(l) => l.to_vec(),
        None => vec![1.0; ne],
    };
    // checked before scaling, so a bad length is named as given
    EdgeLengths::new(graph, raw.clone())?;
    let h = raw.iter().sum::<f64>() / ne as f64;
    let unit = EdgeLengths::new(graph, raw.iter().map(|l| l / h).collect())?;
    let geo = Intrinsic::new(graph, unit)?;
    let calc = Calculus::<_, Dim1>::new(&geo)?;
    let mut model = AtModel::with_solver(
        &calc,
        Variant::U0V1,
        signal,
        Alpha::Uniform(options.alpha),
        options.solver,
    )?;
    let report = model.solve(&options.schedule, observer)?;
    Ok(GraphRestoration {
        u: model.u().to_vec(),
        v: model.v().to_vec(),
        report,
        mean_edge_length: h,
    })
}

/// A test signal on a graph: the graph, the clean and the noisy signal (one channel).
#[derive(Clone, Debug)]
pub struct GraphProblem {
    /// The graph.
    pub graph: Graph,
    /// The clean signal.
    pub clean: Vec<f64>,
    /// The clean signal plus Gaussian noise.
    pub noisy: Vec<f64>,
}

impl GraphProblem {
    /// Whether edge e joins two vertices of different clean values (crosses a jump).
    pub fn crosses(&self, e: usize) -> bool {
        let [a, b] = self.graph.edges()[e];
        self.clean[a as usize] != self.clean[b as usize]
    }
}

/// A path of `pieces · length` vertices, edges (i, i+1), whose clean signal is constant on
/// each run of `length` vertices with the values `levels` (cycled), plus Gaussian noise σ.
///
/// # Errors
/// [`PhaseFieldError::InvalidParameter`] for fewer than 2 vertices or no level.
pub fn path_in_pieces(
    pieces: usize,
    length: usize,
    levels: &[f64],
    sigma: f64,
    seed: u64,
) -> Result<GraphProblem, PhaseFieldError> {
    let n = pieces * length;
    if n < 2 || levels.is_empty() {
        return Err(PhaseFieldError::InvalidParameter {
            name: "path",
            value: format!("{pieces} pieces of {length}, {} levels", levels.len()),
            reason: "needs at least 2 vertices and one level",
        });
    }
    let edges = (0..n - 1).map(|i| [i as u32, i as u32 + 1]).collect();
    let clean: Vec<f64> = (0..n)
        .map(|i| levels[(i / length) % levels.len()])
        .collect();
    let noisy = add_noise(&clean, sigma, seed);
    Ok(GraphProblem {
        graph: Graph::new(n, edges)?,
        clean,
        noisy,
    })
}

/// Two communities of `size` vertices (0..size and size..2·size), each with `size · degree
/// / 2` random edges inside (so about `degree` edges per vertex, a spanning path included
/// so each is connected), joined by `crossing` random edges; signal 0 on the first, 1 on the
/// second, plus Gaussian noise σ. Edges are oriented at random.
///
/// # Errors
/// [`PhaseFieldError::InvalidParameter`] for communities of fewer than 2 vertices.
pub fn two_communities(
    size: usize,
    degree: usize,
    crossing: usize,
    sigma: f64,
    seed: u64,
) -> Result<GraphProblem, PhaseFieldError> {
    if size < 2 {
        return Err(PhaseFieldError::InvalidParameter {
            name: "community size",
            value: size.to_string(),
            reason: "needs at least 2 vertices",
        });
    }
    let mut rng = Rng::new(seed ^ 0x5eed);
    let mut pick = |m: usize| (rng.next_u64() % m as u64) as usize;
    let mut edges: Vec<[u32; 2]> = Vec::new();
    let mut push = |a: usize, b: usize, flip: bool| {
        edges.push(if flip {
            [b as u32, a as u32]
        } else {
            [a as u32, b as u32]
        });
    };
    for c in 0..2 {
        let base = c * size;
        for i in 0..size - 1 {
            push(base + i, base + i + 1, pick(2) == 1);
        }
        let mut k = size - 1;
        while k < size * degree / 2 {
            let (a, b) = (pick(size), pick(size));
            if a != b {
                push(base + a, base + b, pick(2) == 1);
                k += 1;
            }
        }
    }
    for _ in 0..crossing {
        let (a, b) = (pick(size), size + pick(size));
        push(a, b, pick(2) == 1);
    }
    let clean: Vec<f64> = (0..2 * size)
        .map(|i| if i < size { 0.0 } else { 1.0 })
        .collect();
    let noisy = add_noise(&clean, sigma, seed);
    Ok(GraphProblem {
        graph: Graph::new(2 * size, edges)?,
        clean,
        noisy,
    })
}

fn add_noise(clean: &[f64], sigma: f64, seed: u64) -> Vec<f64> {
    let mut rng = Rng::new(seed);
    clean.iter().map(|c| c + sigma * rng.normal()).collect()
}

/// The root-mean-square difference of two signals of the same length.
pub fn rms(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len().max(1) as f64;
    (a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum::<f64>() / n).sqrt()
}

//! How a command ends: the exit status, the one-line message on stderr and, with `--json`,
//! one JSON object on stdout.
//!
//! Exit statuses: 0 success, 1 bad input (a file, a mesh, a parameter), 2 usage (clap's
//! own status for unknown flags and missing arguments, and the combinations of options
//! refused before any work, [`Usage`]), 3 numerical failure (a system that is not positive
//! definite or is singular, an iteration that did not converge).
//!
//! With `--json`, a failure prints `{"error": {"kind": KIND, "message": MESSAGE}}` on
//! stdout, MESSAGE the line printed on stderr (after `stokes: error: `) and KIND the class of
//! the error, a stable snake_case name ([`kind`]): `usage` for a usage error, the library
//! error's variant for the others (`io`, `parse`, `truncated`, `non_manifold_edge`,
//! `not_positive_definite`, `no_convergence`, `invalid_parameter`, …), and `invalid_input`
//! for what the command itself refused. A command that failed after computing a partial
//! answer (Ricci flow at its iteration cap: `converged: false`) adds its fields to that
//! object ([`Reported`]).

use clap::{CommandFactory, FromArgMatches};
use serde_json::{Value, json};
use std::error::Error;
use std::process::ExitCode;
use stokes_complex::ComplexError;
use stokes_complex::io::IoError;
use stokes_dec::DecError;
use stokes_fields::FieldsError;
use stokes_phasefield::PhaseFieldError;
use stokes_topology::TopologyError;

/// Bad input.
pub const BAD_INPUT: u8 = 1;
/// A usage error.
pub const USAGE: u8 = 2;
/// A numerical failure.
pub const NUMERICAL: u8 = 3;

/// A combination of options refused before any work (exit status 2, kind `usage`), such as
/// `--out -` with `--json`.
#[derive(Debug)]
pub struct Usage(pub String);

impl std::fmt::Display for Usage {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl Error for Usage {}

/// A failure that comes with the report of what was computed before it: with `--json` its
/// fields are printed in the error object (`{"error": {…}, "converged": false, …}`), so
/// that stdout still holds one JSON object.
#[derive(Debug)]
pub struct Reported {
    /// The fields of the report.
    pub report: serde_json::Map<String, Value>,
    /// The failure.
    pub error: Box<dyn Error>,
}

impl std::fmt::Display for Reported {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        self.error.fmt(f)
    }
}

impl Error for Reported {
    fn source(&self) -> Option<&(dyn Error + 'static)> {
        Some(&*self.error)
    }
}

/// The error inside a [`Reported`], or `e` itself.
fn unreported<'a>(e: &'a (dyn Error + 'static)) -> &'a (dyn Error + 'static) {
    match e.downcast_ref::<Reported>() {
        Some(r) => unreported(&*r.error),
        None => e,
    }
}

fn dec_is_numerical(e: &DecError) -> bool {
    matches!(
        e,
        DecError::NotPositiveDefinite { .. }
            | DecError::Singular { .. }
            | DecError::NoConvergence { .. }
            | DecError::FlipLimit { .. }
            | DecError::LinearAlgebra(_)
    )
}

/// Whether the error (or the library error it wraps) is a numerical failure.
pub fn is_numerical(e: &(dyn Error + 'static)) -> bool {
    let e = unreported(e);
    if let Some(e) = e.downcast_ref::<DecError>() {
        return dec_is_numerical(e);
    }
    if let Some(e) = e.downcast_ref::<FieldsError>() {
        return match e {
            FieldsError::Dec(d) => dec_is_numerical(d),
            FieldsError::Topology(TopologyError::Dec(d)) => dec_is_numerical(d),
            FieldsError::RicciNoConvergence { .. }
            | FieldsError::RicciLineSearch { .. }
            | FieldsError::RicciFlipLimit { .. } => true,
            _ => false,
        };
    }
    if let Some(e) = e.downcast_ref::<TopologyError>() {
        return match e {
            TopologyError::Dec(d) => dec_is_numerical(d),
            TopologyError::SingularMatrix { .. } => true,
            _ => false,
        };
    }
    if let Some(e) = e.downcast_ref::<PhaseFieldError>() {
        return match e {
            PhaseFieldError::Dec(d) => dec_is_numerical(d),
            PhaseFieldError::NotConverged { .. } | PhaseFieldError::NonFiniteResult { .. } => true,
            _ => false,
        };
    }
    false
}

/// The exit status for an error of a command.
pub fn code(e: &(dyn Error + 'static)) -> u8 {
    if unreported(e).is::<Usage>() {
        USAGE
    } else if is_numerical(e) {
        NUMERICAL
    } else {
        BAD_INPUT
    }
}

/// The snake_case name of a variant from its `Debug` form (`NoConvergence { .. }` →
/// `no_convergence`): the kind of a variant added after the tables below.
fn variant_name(e: &dyn std::fmt::Debug) -> String {
    let d = format!("{e:?}");
    let name: String = d
        .chars()
        .take_while(|c| c.is_ascii_alphanumeric())
        .collect();
    let mut out = String::new();
    for (i, c) in name.chars().enumerate() {
        if c.is_ascii_uppercase() {
            if i > 0 {
                out.push('_');
            }
            out.push(c.to_ascii_lowercase());
        } else {
            out.push(c);
        }
    }
    out
}

fn complex_kind(e: &ComplexError) -> String {
    #[allow(unreachable_patterns)]
    let k = match e {
        ComplexError::Empty => "empty",
        ComplexError::IndexOutOfRange { .. } => "index_out_of_range",
        ComplexError::RepeatedVertex { .. } => "repeated_vertex",
        ComplexError::RepeatedCell { .. } => "repeated_cell",
        ComplexError::BadCellSize { .. } => "bad_cell_size",
        ComplexError::DimensionTooLarge { .. } => "dimension_too_large",
        ComplexError::NonManifoldEdge { .. } => "non_manifold_edge",
        ComplexError::NonManifoldVertex { .. } => "non_manifold_vertex",
        ComplexError::InconsistentOrientation { .. } => "inconsistent_orientation",
        ComplexError::NonFiniteCoordinate { .. } => "non_finite_coordinate",
        ComplexError::LengthMismatch { .. } => "length_mismatch",
        ComplexError::DegenerateFace { .. } => "degenerate_face",
        ComplexError::InvalidLength { .. } => "invalid_length",
        ComplexError::DegreeOutOfRange { .. } => "degree_out_of_range",
        ComplexError::InvalidGrid(_) => "invalid_grid",
        ComplexError::InvalidParameter { .. } => "invalid_parameter",
        ComplexError::TooLarge(_) => "too_large",
        other => return variant_name(other),
    };
    k.to_string()
}

fn io_kind(e: &IoError) -> String {
    #[allow(unreachable_patterns)]
    let k = match e {
        IoError::Io { .. } => "io",
        IoError::Parse { .. } => "parse",
        IoError::Truncated { .. } => "truncated",
        IoError::UnsupportedFormat(_) => "unsupported_format",
        IoError::Unsupported { .. } => "unsupported",
        IoError::Complex(c) => return complex_kind(c),
        other => return variant_name(other),
    };
    k.to_string()
}

fn dec_kind(e: &DecError) -> String {
    #[allow(unreachable_patterns)]
    let k = match e {
        DecError::Complex(c) => return complex_kind(c),
        DecError::DimensionMismatch { .. } => "dimension_mismatch",
        DecError::WrongComplex { .. } => "wrong_complex",
        DecError::LengthMismatch { .. } => "length_mismatch",
        DecError::Unsupported { .. } => "unsupported",
        DecError::DegenerateCell { .. } => "degenerate_cell",
        DecError::DegenerateDualCell { .. } => "degenerate_dual_cell",
        DecError::InvalidMetric { .. } => "invalid_metric",
        DecError::NotPositiveDefinite { .. } => "not_positive_definite",
        DecError::Singular { .. } => "singular",
        DecError::PatternMismatch => "pattern_mismatch",
        DecError::LinearAlgebra(_) => "linear_algebra",
        DecError::NonFinite { .. } => "non_finite",
        DecError::NoConvergence { .. } => "no_convergence",
        DecError::FlipLimit { .. } => "flip_limit",
        DecError::FlipFailed { .. } => "flip_failed",
        DecError::NotATriangle { .. } => "not_triangle",
        DecError::InvalidParameter { .. } => "invalid_parameter",
        other => return variant_name(other),
    };
    k.to_string()
}

fn topology_kind(e: &TopologyError) -> String {
    #[allow(unreachable_patterns)]
    let k = match e {
        TopologyError::Overflow { .. } => "overflow",
        TopologyError::Complex(c) => return complex_kind(c),
        TopologyError::Dec(d) => return dec_kind(d),
        TopologyError::Hodge { .. } => "unsupported",
        TopologyError::SingularMatrix { .. } => "singular",
        TopologyError::BadPath { .. } => "bad_path",
        TopologyError::InvalidPath { .. } => "invalid_path",
        TopologyError::VertexOutOfRange { .. } => "index_out_of_range",
        TopologyError::UnreferencedVertex { .. } => "unreferenced_vertex",
        TopologyError::EdgeOutOfRange { .. } => "index_out_of_range",
        TopologyError::TreeEdge { .. } => "tree_edge",
        TopologyError::LengthMismatch { .. } => "length_mismatch",
        TopologyError::InvalidLength { .. } => "invalid_length",
        TopologyError::NonOrientable => "non_orientable",
        TopologyError::LoopOnBoundary { .. } => "loop_on_boundary",
        TopologyError::NotACycle { .. } => "not_a_cycle",
        TopologyError::NotABasis => "not_a_basis",
        other => return variant_name(other),
    };
    k.to_string()
}

fn fields_kind(e: &FieldsError) -> String {
    #[allow(unreachable_patterns)]
    let k = match e {
        FieldsError::Complex(c) => return complex_kind(c),
        FieldsError::Dec(d) => return dec_kind(d),
        FieldsError::Topology(t) => return topology_kind(t),
        FieldsError::RicciIo(io) => return io_kind(io),
        FieldsError::FieldNotTriangle { .. } => "not_triangle",
        FieldsError::FieldNotOrientable => "non_orientable",
        FieldsError::FieldDegenerateFace { .. } => "triangle_inequality",
        FieldsError::FieldNotClosed { .. } => "not_closed",
        FieldsError::IndexSumMismatch { .. } => "index_sum_mismatch",
        FieldsError::BadSingularity { .. } => "bad_singularity",
        FieldsError::BrokenPath { .. } => "broken_path",
        FieldsError::FieldInvalidParameter { .. } => "invalid_parameter",
        FieldsError::FieldLengthMismatch { .. } => "length_mismatch",
        FieldsError::FieldUnsupported { .. } => "unsupported",
        FieldsError::RicciGaussBonnet { .. } => "gauss_bonnet",
        FieldsError::RicciBadCone { .. } => "bad_cone",
        FieldsError::RicciNoConvergence { .. } => "no_convergence",
        FieldsError::RicciTriangleInequality { .. } => "triangle_inequality",
        FieldsError::RicciLineSearch { .. } => "line_search",
        FieldsError::RicciFlipLimit { .. } => "flip_limit",
        other => return variant_name(other),
    };
    k.to_string()
}

fn phasefield_kind(e: &PhaseFieldError) -> String {
    #[allow(unreachable_patterns)]
    let k = match e {
        PhaseFieldError::Dec(d) => return dec_kind(d),
        PhaseFieldError::Complex(c) => return complex_kind(c),
        PhaseFieldError::NonPositive { .. } => "non_positive",
        PhaseFieldError::InvalidParameter { .. } => "invalid_parameter",
        PhaseFieldError::LengthMismatch { .. } => "length_mismatch",
        PhaseFieldError::SizeMismatch { .. } => "size_mismatch",
        PhaseFieldError::ChannelMismatch { .. } => "channel_mismatch",
        PhaseFieldError::Unsupported { .. } => "unsupported",
        PhaseFieldError::NotConverged { .. } => "no_convergence",
        PhaseFieldError::NotTriangle { .. } => "not_triangle",
        PhaseFieldError::DegenerateFace { .. } => "degenerate_face",
        PhaseFieldError::FaceOutOfRange { .. } => "index_out_of_range",
        PhaseFieldError::NonPositiveStar { .. } => "non_positive_star",
        other => return variant_name(other),
    };
    k.to_string()
}

/// The class of an error, a stable snake_case name: `usage` for [`Usage`]; for a library
/// error the name of its innermost variant, with the same name for the same class across
/// crates (`no_convergence` for `DecError::NoConvergence`, `FieldsError::RicciNoConvergence`
/// and `PhaseFieldError::NotConverged`; `not_triangle`, `invalid_parameter`,
/// `length_mismatch`, `index_out_of_range`, `unsupported`, `singular` likewise); `io` for an
/// operating-system error; `invalid_input` for a message of the command itself (an option
/// value out of range, options that exclude each other, a file's content it checked).
pub fn kind(e: &(dyn Error + 'static)) -> String {
    let e = unreported(e);
    if e.is::<Usage>() {
        return "usage".into();
    }
    if let Some(e) = e.downcast_ref::<IoError>() {
        return io_kind(e);
    }
    if let Some(e) = e.downcast_ref::<ComplexError>() {
        return complex_kind(e);
    }
    if let Some(e) = e.downcast_ref::<DecError>() {
        return dec_kind(e);
    }
    if let Some(e) = e.downcast_ref::<TopologyError>() {
        return topology_kind(e);
    }
    if let Some(e) = e.downcast_ref::<FieldsError>() {
        return fields_kind(e);
    }
    if let Some(e) = e.downcast_ref::<PhaseFieldError>() {
        return phasefield_kind(e);
    }
    if e.is::<std::io::Error>() {
        return "io".into();
    }
    "invalid_input".into()
}

/// The JSON error object of a failure: `{"error": {"kind", "message"}}`, with the fields of
/// a [`Reported`] failure's report after it.
pub fn error_object(e: &(dyn Error + 'static), message: &str) -> Value {
    let mut o = serde_json::Map::new();
    o.insert("error".into(), json!({"kind": kind(e), "message": message}));
    if let Some(r) = e.downcast_ref::<Reported>() {
        for (k, v) in &r.report {
            if k != "error" {
                o.insert(k.clone(), v.clone());
            }
        }
    }
    Value::Object(o)
}

/// Whether `--json` is among the arguments (before a `--`): for the usage errors clap
/// reports before there are parsed arguments to ask.
fn json_in_args() -> bool {
    std::env::args_os()
        .skip(1)
        .take_while(|a| a != "--")
        .any(|a| a == "--json")
}

/// Parses the command line as clap does, and tells whether the subcommand was given
/// `--json` (its argument `json`, whatever the subcommand). On a usage error: clap's
/// message on stderr, with `--json` the error object (kind `usage`, clap's first line) on
/// stdout, and status 2; `--help` and `--version` print and exit 0.
///
/// # Errors
/// The exit code to end with.
pub fn parse<C: CommandFactory + FromArgMatches>() -> Result<(C, bool), ExitCode> {
    let fail = |e: clap::Error| {
        let _ = e.print();
        if e.use_stderr() && json_in_args() {
            let text = e.render().to_string();
            let first = text.lines().next().unwrap_or_default();
            let message = first.strip_prefix("error: ").unwrap_or(first);
            println!(
                "{}",
                json!({"error": {"kind": "usage", "message": message}})
            );
        }
        ExitCode::from(u8::try_from(e.exit_code()).unwrap_or(USAGE))
    };
    let matches = C::command().try_get_matches().map_err(fail)?;
    let json = matches
        .subcommand()
        .is_some_and(|(_, m)| matches!(m.try_get_one::<bool>("json"), Ok(Some(true))));
    let cli = C::from_arg_matches(&matches).map_err(fail)?;
    Ok((cli, json))
}

/// Ends a command: on success, what it held for stdout ([`crate::stdio::flush`]) and status
/// 0; on failure, one line on stderr, with `json` the [`error_object`] on stdout, and the
/// status of [`code`].
pub fn finish(result: crate::CliResult<()>, json: bool) -> ExitCode {
    let result = result.and_then(|()| crate::stdio::flush().map_err(Into::into));
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            // one line, whatever the message holds
            let line = e.to_string().replace('\n', " ");
            eprintln!("stokes: error: {line}");
            if json {
                println!("{}", error_object(&*e, &line));
            }
            ExitCode::from(code(&*e))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numerical_failures_are_told_apart_from_bad_input() {
        let singular: Box<dyn Error> = Box::new(DecError::NoConvergence {
            what: "an eigensolver".into(),
            residual: 1.0,
            tolerance: 1e-10,
        });
        assert_eq!(code(&*singular), NUMERICAL);
        let wrapped: Box<dyn Error> = Box::new(TopologyError::Dec(DecError::NotPositiveDefinite {
            pivot: 3,
            n: 10,
        }));
        assert_eq!(code(&*wrapped), NUMERICAL);
        // a NaN where a regularised normal should be is a numerical failure too
        let nan: Box<dyn Error> = Box::new(PhaseFieldError::NonFiniteResult {
            what: "regularised vector",
            cell: 4,
        });
        assert_eq!(code(&*nan), NUMERICAL);
        let capped: Box<dyn Error> = Box::new(FieldsError::RicciNoConvergence {
            iterations: 1,
            max_error: 0.2,
            tolerance: 1e-10,
            limiting_face: Some(7),
        });
        assert_eq!(code(&*capped), NUMERICAL);
        let bad: Box<dyn Error> = "no such file".into();
        assert_eq!(code(&*bad), BAD_INPUT);
        let bad: Box<dyn Error> = Box::new(TopologyError::NonOrientable);
        assert_eq!(code(&*bad), BAD_INPUT);
        let usage: Box<dyn Error> = Box::new(Usage("--out - and --json".into()));
        assert_eq!(code(&*usage), USAGE);
        let reported: Box<dyn Error> = Box::new(Reported {
            report: serde_json::Map::new(),
            error: Box::new(FieldsError::RicciNoConvergence {
                iterations: 1,
                max_error: 0.5,
                tolerance: 1e-10,
                limiting_face: None,
            }),
        });
        assert_eq!(code(&*reported), NUMERICAL);
    }

    #[test]
    fn kinds_name_the_innermost_class() {
        let k = |e: Box<dyn Error>| kind(&*e);
        let npd = DecError::NotPositiveDefinite { pivot: 3, n: 10 };
        assert_eq!(k(Box::new(npd.clone())), "not_positive_definite");
        assert_eq!(
            k(Box::new(TopologyError::Dec(npd.clone()))),
            "not_positive_definite"
        );
        assert_eq!(
            k(Box::new(FieldsError::Topology(TopologyError::Dec(npd)))),
            "not_positive_definite"
        );
        let edge = ComplexError::NonManifoldEdge {
            a: 1,
            b: 2,
            count: 3,
            f0: 0,
            f1: 3,
            f2: 5,
        };
        assert_eq!(k(Box::new(edge.clone())), "non_manifold_edge");
        assert_eq!(
            k(Box::new(IoError::Complex(edge.clone()))),
            "non_manifold_edge"
        );
        assert_eq!(k(Box::new(DecError::Complex(edge))), "non_manifold_edge");
        let missing = IoError::Io {
            path: "x.obj".into(),
            source: std::io::Error::from(std::io::ErrorKind::NotFound),
        };
        assert_eq!(k(Box::new(missing)), "io");
        let parse = IoError::Parse {
            format: "OBJ",
            line: 3,
            message: "bad".into(),
        };
        assert_eq!(k(Box::new(parse)), "parse");
        // one name for one class across crates
        assert_eq!(
            k(Box::new(FieldsError::RicciNoConvergence {
                iterations: 1,
                max_error: 0.5,
                tolerance: 1e-10,
                limiting_face: None,
            })),
            "no_convergence"
        );
        assert_eq!(
            k(Box::new(DecError::NoConvergence {
                what: "x".into(),
                residual: 1.0,
                tolerance: 0.1,
            })),
            "no_convergence"
        );
        assert_eq!(k(Box::new(Usage("u".into()))), "usage");
        assert_eq!(k("--n must be at least 1".into()), "invalid_input");
        assert_eq!(variant_name(&DecError::PatternMismatch), "pattern_mismatch");
        assert_eq!(
            variant_name(&TopologyError::NonOrientable),
            "non_orientable"
        );
        assert_eq!(
            variant_name(&DecError::NotPositiveDefinite { pivot: 0, n: 1 }),
            "not_positive_definite"
        );
    }

    #[test]
    fn the_error_object_holds_the_report() {
        let mut report = serde_json::Map::new();
        report.insert("converged".into(), json!(false));
        report.insert("iterations".into(), json!(7));
        let e: Box<dyn Error> = Box::new(Reported {
            report,
            error: Box::new(FieldsError::RicciNoConvergence {
                iterations: 7,
                max_error: 0.5,
                tolerance: 1e-10,
                limiting_face: None,
            }),
        });
        let o = error_object(&*e, "the message");
        assert_eq!(o["error"]["kind"], "no_convergence");
        assert_eq!(o["error"]["message"], "the message");
        assert_eq!(o["converged"], false);
        assert_eq!(o["iterations"], 7);
        assert_eq!(o.as_object().map(|m| m.len()), Some(3));
    }
}

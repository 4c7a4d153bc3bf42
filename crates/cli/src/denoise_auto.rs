//! `stokes denoise --params auto`: α and λ chosen from the image
//! ([`stokes_phasefield::params::restore_auto`]), with a progress bar and its report.

use crate::denoise::Problem;
use serde_json::{Value, json};
use stokes_phasefield::Event;
use stokes_phasefield::images::{Restoration, RestoreOptions};
use stokes_phasefield::params::{self, AutoParams};

/// Runs the parameter choice and the restoration it settles on.
pub(crate) fn run_auto(
    problem: &Problem,
    options: &RestoreOptions,
    hidden: bool,
) -> crate::CliResult<(Restoration, AutoParams)> {
    let s = &options.schedule;
    let per_run = (s.epsilons.len() * s.max_iter) as u64;
    let pb = crate::progress::bar(per_run * params::MAX_EVALUATIONS as u64, hidden);
    let mut runs = 0u64;
    let out = params::restore_auto(
        &problem.image,
        problem.mask.as_ref(),
        options,
        |e| match e {
            Event::Alternation { record, .. } => {
                pb.set_position(
                    runs * per_run
                        + record.epsilon_index as u64 * s.max_iter as u64
                        + record.iteration as u64,
                );
                pb.set_message(format!("α search, run {}, ε={}", runs + 1, record.epsilon));
            }
            Event::LambdaDone { .. } => runs += 1,
            Event::Stage(_) => {}
        },
    );
    pb.finish_and_clear();
    Ok(out?)
}

/// The `params` object of `--json`: how α and λ were chosen.
pub(crate) fn params_json(auto: bool, explicit: bool, p: Option<&AutoParams>) -> Value {
    match p {
        Some(p) if auto => json!({
            "rule": p.rule.name(),
            "sigma": p.sigma,
            "alpha": p.alpha,
            "lambda": p.lambda,
            "target_residual": p.target,
            "residual": p.residual,
            "evaluations": p.tried.len(),
            "tried": p.tried.iter().map(|&(a, r)| json!({"alpha": a, "residual": r})).collect::<Vec<_>>(),
            "converged": p.converged,
        }),
        _ => json!({ "rule": if explicit { "explicit" } else { "classic" } }),
    }
}

/// The text line of the parameter choice.
pub(crate) fn params_line(p: &AutoParams) -> String {
    format!(
        "parameters ({}): noise σ̂ {:.4}, λ {:.5}, α {:.4} (residual {:.3e} for target {:.3e}, {} run{}{})",
        p.rule.name(),
        p.sigma,
        p.lambda,
        p.alpha,
        p.residual,
        p.target,
        p.tried.len(),
        if p.tried.len() == 1 { "" } else { "s" },
        if p.converged {
            ""
        } else {
            "; the α search stopped at its cap"
        }
    )
}

/// The number of coarsenings of `--coarse-to-fine [N]`: None without the flag, the hole's
/// default ([`stokes_phasefield::coarse_to_fine::default_levels`]) for "auto".
pub(crate) fn coarse_levels(
    arg: Option<&str>,
    problem: &Problem,
) -> crate::CliResult<Option<usize>> {
    let Some(arg) = arg else { return Ok(None) };
    let Some(mask) = problem.mask.as_ref() else {
        return Err("--coarse-to-fine needs --mask (it is an inpainting method)".into());
    };
    if arg == "auto" {
        return Ok(Some(stokes_phasefield::coarse_to_fine::default_levels(
            &problem.image,
            mask,
        )?));
    }
    arg.parse::<usize>().map(Some).map_err(|_| {
        format!("--coarse-to-fine {arg}: expected a number of levels or nothing").into()
    })
}

//! Figures of trajectories and plans: the schedule of a plan (which legs when, with their
//! safety margins over time) and the tracking error of a simulation along a trajectory.

use super::{LinePlot, Series, draw_line_plot};
use anyhow::Result;
use legsight_solver::plan::Plan;
use legsight_solver::servo::Simulation;
use std::path::{Path, PathBuf};

/// The schedule of a feasible plan: for every segment (one colour and legend entry per
/// segment, labelled with its legs and time span) the margins `d / d_min` (singularity
/// distance over its threshold) and `sep / sep_min` (distance to the nearest other real
/// solution over its threshold) against time, log scale, with the threshold 1 drawn.
pub fn schedule_figure(plan: &Plan, path: &Path) -> Result<()> {
    let o = &plan.options;
    let mut series = Vec::new();
    for (k, g) in plan.segments.iter().enumerate() {
        let points = |f: &dyn Fn(&legsight_solver::plan::ScheduleSample) -> f64| {
            plan.samples
                .iter()
                .filter(|s| s.segment == k)
                .map(|s| (s.t, f(s)))
                .collect()
        };
        series.push(Series {
            label: format!(
                "legs {} ({:.2}-{:.2} s): singularity distance / {}",
                g.legs, g.t_start, g.t_end, o.min_singularity
            ),
            points: points(&|s| s.singularity_distance / o.min_singularity),
        });
        series.push(Series {
            label: format!("legs {}: separation / {} m", g.legs, o.min_separation),
            points: points(&|s| s.separation / o.min_separation),
        });
    }
    let (t0, t1) = (0.0, plan.trajectory.duration());
    series.push(Series {
        label: "threshold".into(),
        points: vec![(t0, 1.0), (t1, 1.0)],
    });
    draw_line_plot(
        &LinePlot {
            title: format!(
                "Plan: {} segment(s), {} switch(es); safety margins of the observed legs",
                plan.segments.len(),
                plan.switches
            ),
            x_label: "t (s)".into(),
            y_label: "margin (value / threshold)".into(),
            log_y: true,
            series,
            size: (820, 480),
        },
        path,
    )
}

/// `F-tracking-error.EXT` beside the figure prefix `F` (as the simulation's other figures).
pub fn tracking_path(path: &Path) -> PathBuf {
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .unwrap_or("png")
        .to_string();
    let mut s = path.with_extension("").into_os_string();
    s.push(format!("-tracking-error.{ext}"));
    PathBuf::from(s)
}

/// The tracking error (mm, distance to the desired pose) against time, the observed legs of
/// each period in the legend.
pub fn tracking_figure(sim: &Simulation, path: &Path) -> Result<()> {
    let series = sim
        .schedule
        .iter()
        .enumerate()
        .map(|(k, (t, legs))| Series {
            label: format!("legs {legs} from t = {t:.3} s"),
            points: sim
                .samples
                .iter()
                .filter(|s| s.segment == k)
                .map(|s| (s.t, 1e3 * s.tracking_error))
                .collect(),
        })
        .collect();
    draw_line_plot(
        &LinePlot {
            title: "Tracking error (distance to the desired pose)".into(),
            x_label: "t (s)".into(),
            y_label: "tracking error (mm)".into(),
            log_y: false,
            series,
            size: (720, 440),
        },
        path,
    )
}

//! PNG plots of a scenario (plotters): what the paper's figures 5-7 and 9 show.
//!
//! - `path.png`: x-y path of the axle midpoint of every run against the reference (Fig. 5a-7a);
//! - `arm.png`: arm joint angles against their references (Fig. 5b-7b);
//! - `errors.png`: position error and the velocity errors e_c (Fig. 7c);
//! - `friction_nn.png`: the friction in reduced coordinates against the networks' outputs (Fig. 7d-e).
//!
//! The time plots shade the windows of the injected faults (light red, at least one control period wide
//! on screen).

use super::error::Error;
use super::run::{Row, RunResult};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

const PALETTE: [RGBColor; 5] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
];
const FONT: &str = "sans-serif";

/// A named polyline.
struct Series {
    name: String,
    color: RGBColor,
    points: Vec<(f64, f64)>,
}

fn range(series: &[Series], pick: impl Fn(&(f64, f64)) -> f64) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for p in series.iter().flat_map(|s| s.points.iter()) {
        let v = pick(p);
        if v.is_finite() {
            lo = lo.min(v);
            hi = hi.max(v);
        }
    }
    if !lo.is_finite() {
        return (-1.0, 1.0);
    }
    let pad = ((hi - lo) * 0.05).max(1e-9 + 1e-6 * lo.abs().max(hi.abs()));
    (lo - pad, hi + pad)
}

fn panel(
    area: &DrawingArea<BitMapBackend<'_>, Shift>,
    title: &str,
    x_desc: &str,
    y_desc: &str,
    series: &[Series],
    windows: &[(f64, f64)],
) -> Result<(), String> {
    let (x0, x1) = range(series, |p| p.0);
    let (y0, y1) = range(series, |p| p.1);
    let mut chart = ChartBuilder::on(area)
        .caption(title, (FONT, 18))
        .margin(8)
        .x_label_area_size(36)
        .y_label_area_size(64)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(|e| format!("{e:?}"))?;
    chart
        .configure_mesh()
        .x_desc(x_desc)
        .y_desc(y_desc)
        .label_style((FONT, 12))
        .draw()
        .map_err(|e| format!("{e:?}"))?;
    // Fault windows under the curves; a zero-length fault still gets a visible band.
    let min_width = (x1 - x0) * 2e-3;
    chart
        .draw_series(windows.iter().map(|(a, d)| {
            Rectangle::new(
                [(*a, y0), (*a + d.max(min_width), y1)],
                RGBColor(255, 160, 160).mix(0.5).filled(),
            )
        }))
        .map_err(|e| format!("{e:?}"))?;
    for s in series {
        let color = s.color;
        chart
            .draw_series(LineSeries::new(
                s.points.iter().copied(),
                color.stroke_width(2),
            ))
            .map_err(|e| format!("{e:?}"))?
            .label(s.name.clone())
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 18, y)], color.stroke_width(2))
            });
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font((FONT, 12))
        .draw()
        .map_err(|e| format!("{e:?}"))?;
    Ok(())
}

/// Columns of the panel grid: one up to four panels, two up to twelve, then three, so that a robot
/// with ten joints gets panels of a readable size rather than a strip of slivers.
fn columns(panels: usize) -> usize {
    match panels {
        0..=4 => 1,
        5..=12 => 2,
        _ => 3,
    }
}

/// Draws `panels` panels of `cell` pixels each in a grid of [`columns`] columns, row by row.
fn figure(
    path: &Path,
    cell: (u32, u32),
    panels: usize,
    draw: impl Fn(usize, &DrawingArea<BitMapBackend<'_>, Shift>) -> Result<(), String>,
) -> Result<(), Error> {
    let fail = |reason: String| Error::Plot {
        path: path.to_path_buf(),
        reason,
    };
    let cols = columns(panels);
    let rows = panels.div_ceil(cols).max(1);
    let size = (cell.0 * cols as u32, cell.1 * rows as u32);
    let root = BitMapBackend::new(path, size).into_drawing_area();
    root.fill(&WHITE).map_err(|e| fail(format!("{e:?}")))?;
    let areas = root.split_evenly((rows, cols));
    for (i, a) in areas.iter().enumerate().take(panels) {
        draw(i, a).map_err(fail)?;
    }
    root.present().map_err(|e| fail(format!("{e:?}")))
}

fn series(run: usize, name: &str, rows: &[Row], f: impl Fn(&Row) -> (f64, f64)) -> Series {
    Series {
        name: name.into(),
        color: PALETTE[run % PALETTE.len()],
        points: rows.iter().map(f).collect(),
    }
}

fn black(name: &str, rows: &[Row], f: impl Fn(&Row) -> (f64, f64)) -> Series {
    Series {
        name: name.into(),
        color: BLACK,
        points: rows.iter().map(f).collect(),
    }
}

/// Draws the four PNGs of a scenario into `dir`.
pub fn draw_all(dir: &Path, scenario: &str, runs: &[RunResult]) -> Result<(), Error> {
    let Some(first) = runs.first() else {
        return Ok(());
    };
    let na = first.rows.first().map_or(0, |r| r.arm().len());
    let name = |r: &RunResult| r.metrics.controller.clone();
    let windows: Vec<(f64, f64)> = first
        .faults
        .faults
        .iter()
        .map(|f| (f.at, f.duration))
        .collect();
    let w = windows.as_slice();

    figure(&dir.join("path.png"), (900, 800), 1, |_, a| {
        // The reference is drawn last so that it stays visible on top of paths that follow it closely.
        let mut s: Vec<Series> = runs
            .iter()
            .enumerate()
            .map(|(i, run)| series(i, &name(run), &run.rows, |r| (r.pose[0], r.pose[1])))
            .collect();
        s.push(black("reference", &first.rows, |r| {
            (r.reference[0], r.reference[1])
        }));
        panel(
            a,
            &format!("{scenario}: axle midpoint path"),
            "x (m)",
            "y (m)",
            &s,
            &[],
        )
    })?;

    figure(&dir.join("arm.png"), (1000, 320), na.max(1), |j, a| {
        let mut s = vec![black("reference", &first.rows, |r| {
            (r.t, r.arm_reference().get(j).copied().unwrap_or(0.0))
        })];
        s.extend(runs.iter().enumerate().map(|(i, run)| {
            series(i, &name(run), &run.rows, |r| {
                (r.t, r.arm().get(j).copied().unwrap_or(0.0))
            })
        }));
        panel(
            a,
            &format!("{scenario}: arm joint {}", j + 1),
            "t (s)",
            "q (rad or m)",
            &s,
            w,
        )
    })?;

    figure(&dir.join("errors.png"), (1000, 300), 3, |k, a| {
        let (title, unit) = [
            ("position error |p_ref - p|", "m"),
            ("velocity error e_c (v)", "m/s"),
            ("velocity error e_c (omega)", "rad/s"),
        ][k];
        let s: Vec<Series> = runs
            .iter()
            .enumerate()
            .map(|(i, run)| {
                series(i, &name(run), &run.rows, |r| {
                    (r.t, [r.errors[0], r.e_c[0], r.e_c[1]][k])
                })
            })
            .collect();
        panel(a, &format!("{scenario}: {title}"), "t (s)", unit, &s, w)
    })?;

    let channels = 2 + na;
    let nn_runs: Vec<(usize, &RunResult)> = runs
        .iter()
        .enumerate()
        .filter(|(_, r)| r.rows.iter().any(|row| row.nn().iter().any(|x| *x != 0.0)))
        .collect();
    let friction_source = nn_runs.first().map_or(first, |(_, r)| *r);
    figure(
        &dir.join("friction_nn.png"),
        (1000, 260),
        channels,
        |c, a| {
            let label = match c {
                0 => "v (N)".to_string(),
                1 => "omega (N m)".to_string(),
                j => format!("arm joint {} (N m or N)", j - 1),
            };
            let mut s = vec![black("friction Bbar f", &friction_source.rows, |r| {
                (r.t, r.friction().get(c).copied().unwrap_or(0.0))
            })];
            s.extend(nn_runs.iter().map(|(i, run)| {
                series(*i, &format!("{} output", name(run)), &run.rows, |r| {
                    (r.t, r.nn().get(c).copied().unwrap_or(0.0))
                })
            }));
            panel(
                a,
                &format!("{scenario}: friction vs NN output, {label}"),
                "t (s)",
                &label,
                &s,
                w,
            )
        },
    )?;
    Ok(())
}

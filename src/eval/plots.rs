//! Bench plots (PNG, plotters with an embedded DejaVu Sans font): penetration histogram,
//! per-object hold-test success, and synthesis time vs quality.
use super::bench::ObjectResult;
use crate::error::{Error, Result};
use plotters::prelude::*;
use std::path::Path;

static FONT: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans.ttf");

/// Register the embedded font with plotters (once per process).
pub fn font() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, FONT);
    });
}

fn err<E: std::fmt::Display>(e: E) -> Error {
    Error::Plot(e.to_string())
}

/// Write `penetration_hist.png`, `per_object_success.png`, `time_vs_quality.png` into `out`
/// (each through a temporary file, then renamed).
pub fn write_plots(out: &Path, results: &[ObjectResult], num: usize) -> Result<()> {
    font();
    // 1. penetration depth histogram (mm, 0.25 mm bins up to 5 mm)
    let pens: Vec<f64> = results
        .iter()
        .flat_map(|r| {
            r.grasp_evals
                .iter()
                .map(|g| g.penetration_depth_mm.max(g.object_in_hand_mm))
        })
        .collect();
    crate::atomic::write_with(&out.join("penetration_hist.png"), |p| {
        let root = BitMapBackend::new(&p, (720, 420)).into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        let bins = 20usize;
        let mut counts = vec![0u32; bins];
        for v in &pens {
            counts[((v / 0.25) as usize).min(bins - 1)] += 1;
        }
        let ymax = counts.iter().copied().max().unwrap_or(1).max(1);
        let mut c = ChartBuilder::on(&root)
            .caption("max penetration per grasp (mm)", ("sans-serif", 20))
            .margin(12)
            .x_label_area_size(36)
            .y_label_area_size(48)
            .build_cartesian_2d(0.0..5.0f64, 0u32..ymax + 1)
            .map_err(err)?;
        c.configure_mesh()
            .x_desc("mm (last bin: ≥ 4.75)")
            .y_desc("grasps")
            .draw()
            .map_err(err)?;
        c.draw_series(counts.iter().enumerate().map(|(i, &n)| {
            let x0 = i as f64 * 0.25;
            Rectangle::new([(x0, 0), (x0 + 0.25, n)], BLUE.mix(0.6).filled())
        }))
        .map_err(err)?;
        root.present().map_err(err)?;
        Ok(())
    })?;
    // 2. per-object hold-test success
    crate::atomic::write_with(&out.join("per_object_success.png"), |p| {
        let n = results.len().max(1);
        let root = BitMapBackend::new(&p, (900, 460)).into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        let mut c = ChartBuilder::on(&root)
            .caption(
                "hold-test success per object (bar) and delivered share (dot)",
                ("sans-serif", 20),
            )
            .margin(12)
            .x_label_area_size(36)
            .y_label_area_size(48)
            .build_cartesian_2d(0.0..n as f64, 0.0..1.05f64)
            .map_err(err)?;
        c.configure_mesh()
            .x_desc("object index (per_object.csv order)")
            .y_desc("share")
            .draw()
            .map_err(err)?;
        c.draw_series(results.iter().enumerate().map(|(i, r)| {
            let s = r.eval.as_ref().and_then(|e| e.sim_success_rate).unwrap_or(0.0);
            Rectangle::new([(i as f64 + 0.15, 0.0), (i as f64 + 0.85, s)], GREEN.mix(0.7).filled())
        }))
        .map_err(err)?;
        c.draw_series(results.iter().enumerate().map(|(i, r)| {
            let d = r.grasps as f64 / num.max(1) as f64;
            Circle::new((i as f64 + 0.5, d.min(1.0)), 3, BLACK.filled())
        }))
        .map_err(err)?;
        root.present().map_err(err)?;
        Ok(())
    })?;
    // 3. time vs quality (synthesis seconds vs mean Q1 per object)
    crate::atomic::write_with(&out.join("time_vs_quality.png"), |p| {
        let pts: Vec<(f64, f64)> = results
            .iter()
            .filter_map(|r| r.eval.as_ref().map(|e| (r.time_s, e.q1_mean)))
            .collect();
        let tmax = pts.iter().map(|p| p.0).fold(1.0, f64::max) * 1.1;
        let qmax = pts.iter().map(|p| p.1).fold(0.05, f64::max) * 1.1;
        let root = BitMapBackend::new(&p, (720, 420)).into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        let mut c = ChartBuilder::on(&root)
            .caption("synthesis time vs grasp quality, per object", ("sans-serif", 20))
            .margin(12)
            .x_label_area_size(36)
            .y_label_area_size(56)
            .build_cartesian_2d(0.0..tmax, 0.0..qmax)
            .map_err(err)?;
        c.configure_mesh()
            .x_desc("seconds (grid + optimization)")
            .y_desc("mean Q1")
            .draw()
            .map_err(err)?;
        c.draw_series(pts.iter().map(|&(t, q)| Circle::new((t, q), 4, RED.filled())))
            .map_err(err)?;
        root.present().map_err(err)?;
        Ok(())
    })?;
    Ok(())
}

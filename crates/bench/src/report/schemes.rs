//! Between schemes: `schemes.csv` and each scheme's path against `trs-slerp`'s and
//! `lookat-lerp`'s, rigidity and angular-speed uniformity.

use std::fmt::Write as _;

use anyhow::Result;

use super::Ctx;
use crate::table_out::{full, markdown, opt, sig, Table};

/// `cpu_cost.csv`'s neighbour: `schemes.csv` and `## Between schemes`.
pub(super) fn write(md: &mut String, c: &Ctx) -> Result<()> {
    let (r, labels, dir) = (c.r, &c.labels, c.dir);
    let (scheme_rows, scheme_refusals) = &r.schemes;
    let mut st = Table::new(&[
        "path",
        "scheme",
        "vs_trs_px",
        "vs_trs_eye",
        "vs_trs_depth_px",
        "vs_lookat_px",
        "vs_lookat_eye",
        "rigidity_defect",
        "min_det",
        "speed_nonuniformity",
        "mean_speed_deg",
        "speed_error",
    ]);
    for x in scheme_rows {
        st.push(vec![
            x.path.into(),
            x.scheme.name().into(),
            opt(x.vs_trs_px),
            opt(x.vs_trs_eye),
            opt(x.vs_trs_depth_px),
            opt(x.vs_lookat_px),
            opt(x.vs_lookat_eye),
            full(x.rigidity_defect),
            full(x.min_det),
            x.speed_nonuniformity
                .as_ref()
                .map(|v| full(*v))
                .unwrap_or_default(),
            opt(x.mean_speed_deg),
            x.speed_nonuniformity
                .as_ref()
                .err()
                .cloned()
                .unwrap_or_default(),
        ]);
    }
    st.write_csv(&dir.join("schemes.csv"))?;
    let _ = writeln!(md, "## Between schemes (pixels at {})\n", labels[0]);
    let _ = writeln!(
        md,
        "Each scheme's own path against `trs-slerp`'s and `lookat-lerp`'s, over {} shutter times: the largest ray-angle \
         departure (px), the largest eye distance (scene units), and the screen displacement of points at the subject's \
         distance against `trs-slerp` (shutter-core's `screen_displacement_px`, every pixel corner, {} times; ∞ where a point \
         falls behind the other camera). Rigidity: largest ‖MᵀM − I‖_F and smallest det of the 3×3 part. Speed: \
         (max − min) / mean of the rotation's angular speed (shutter-core's `angular_speed`; 0 is uniform).\n",
        r.config.scheme_times.0, r.config.scheme_times.1
    );
    {
        let header: Vec<String> = [
            "path",
            "scheme",
            "vs trs-slerp (px)",
            "vs lookat-lerp (px)",
            "eye vs trs-slerp",
            "at subject depth vs trs-slerp (px)",
            "‖MᵀM − I‖",
            "min det",
            "speed non-uniformity",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect();
        let rows: Vec<Vec<String>> = scheme_rows
            .iter()
            .map(|x| {
                vec![
                    format!("`{}`", x.path),
                    x.scheme.name().into(),
                    x.vs_trs_px.map_or("—".into(), sig),
                    x.vs_lookat_px.map_or("—".into(), sig),
                    x.vs_trs_eye.map_or("—".into(), sig),
                    x.vs_trs_depth_px.map_or("—".into(), sig),
                    sig(x.rigidity_defect),
                    sig(x.min_det),
                    match &x.speed_nonuniformity {
                        Ok(v) => sig(*v),
                        Err(e) => format!("none: {e}"),
                    },
                ]
            })
            .collect();
        md.push_str(&markdown(&header, &rows));
        md.push('\n');
        for f in scheme_refusals {
            let _ = writeln!(md, "- `{}` refused `{}`: {}", f.scheme, f.path, f.reason);
        }
        md.push('\n');
    }
    Ok(())
}

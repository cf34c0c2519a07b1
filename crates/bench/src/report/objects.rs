//! Moving objects: `objects_error.csv`, `objects_cost.csv` and `## Moving objects`
//! (in `report.md`, and alone in `objects.md` for `shutter bench --only objects`).

use std::fmt::Write as _;
use std::path::Path;

use anyhow::Result;

use crate::objects::{ObjectCostRow, ObjectErrorRow, ObjectResults};
use crate::table_out::{full, markdown as md_table, opt, sig, Table};

/// Write the two CSVs (the parts that ran) into `dir`.
///
/// # Errors
/// When a file cannot be written.
pub(crate) fn write_csv(o: &ObjectResults, dir: &Path) -> Result<()> {
    if let Ok(rows) = &o.errors {
        let mut t = Table::new(&[
            "path",
            "scheme",
            "lookup",
            "n",
            "auto",
            "bound_px",
            "measured_px",
        ]);
        for r in rows {
            t.push(vec![
                r.path.into(),
                r.scheme.name().into(),
                r.lookup.to_string(),
                r.n.to_string(),
                r.auto.to_string(),
                full(r.bound_px),
                full(r.measured_px),
            ]);
        }
        t.write_csv(&dir.join("objects_error.csv"))?;
    }
    if let Some(Ok(rows)) = &o.cost {
        let mut t = Table::new(&[
            "table",
            "case",
            "copies",
            "instances",
            "triangles",
            "box_volume_ratio",
            "gpu_mrays_per_s",
            "cpu_mrays_per_s",
        ]);
        for r in rows {
            t.push(vec![
                r.table.into(),
                r.case.clone(),
                r.copies.to_string(),
                r.instances.to_string(),
                r.triangles.to_string(),
                opt(r.box_volume_ratio),
                full(r.gpu_mrays),
                full(r.cpu_mrays),
            ]);
        }
        t.write_csv(&dir.join("objects_cost.csv"))?;
    }
    Ok(())
}

fn strings(cells: &[&str]) -> Vec<String> {
    cells.iter().map(|s| s.to_string()).collect()
}

/// The error sweep's table: one row per path, scheme and lookup.
fn error_table(md: &mut String, rows: &[ObjectErrorRow], shown: &[usize]) {
    let holds = rows.iter().filter(|r| r.measured_px <= r.bound_px).count();
    let _ = writeln!(
        md,
        "The bound holds (measured ≤ bound) in {holds} of {} rows of `objects_error.csv`.\n",
        rows.len()
    );
    let mut header = strings(&[
        "path",
        "scheme",
        "lookup",
        "auto N (0.05 px)",
        "its bound px",
        "its measured px",
        "worst measured / bound",
    ]);
    header.extend(shown.iter().map(|n| format!("measured px, N = {n}")));
    let mut out = Vec::new();
    let mut keys: Vec<(&str, &str, String)> = Vec::new();
    for r in rows {
        let k = (r.path, r.scheme.name(), r.lookup.to_string());
        if !keys.contains(&k) {
            keys.push(k);
        }
    }
    for (path, scheme, lookup) in keys {
        let group: Vec<&ObjectErrorRow> = rows
            .iter()
            .filter(|r| {
                r.path == path && r.scheme.name() == scheme && r.lookup.to_string() == lookup
            })
            .collect();
        let auto = group.iter().find(|r| r.auto);
        let worst = group
            .iter()
            .filter(|r| r.bound_px > 0.0)
            .map(|r| r.measured_px / r.bound_px)
            .fold(0.0, f64::max);
        let mut cells = vec![
            path.to_string(),
            scheme.to_string(),
            lookup,
            auto.map_or("—".into(), |r| r.n.to_string()),
            auto.map_or("—".into(), |r| sig(r.bound_px)),
            auto.map_or("—".into(), |r| sig(r.measured_px)),
            sig(worst),
        ];
        cells.extend(shown.iter().map(|&n| {
            group
                .iter()
                .find(|r| r.n == n && !r.auto)
                .map_or("—".into(), |r| sig(r.measured_px))
        }));
        out.push(cells);
    }
    md.push_str(&md_table(&header, &out));
}

/// The instancing table and what it says about the linear instance list.
fn instancing_table(md: &mut String, rows: &[ObjectCostRow]) {
    let inst: Vec<&ObjectCostRow> = rows.iter().filter(|r| r.table == "instancing").collect();
    let mut out = Vec::new();
    let mut slowdowns = Vec::new();
    for s in inst.iter().filter(|r| r.case == "static") {
        let Some(m) = inst
            .iter()
            .find(|r| r.case == "moving" && r.copies == s.copies)
        else {
            continue;
        };
        slowdowns.push((
            s.copies,
            s.gpu_mrays / m.gpu_mrays,
            s.cpu_mrays / m.cpu_mrays,
        ));
        out.push(vec![
            s.copies.to_string(),
            s.triangles.to_string(),
            sig(s.gpu_mrays),
            sig(m.gpu_mrays),
            format!("{:.2}×", s.gpu_mrays / m.gpu_mrays),
            sig(s.cpu_mrays),
            sig(m.cpu_mrays),
            format!("{:.2}×", s.cpu_mrays / m.cpu_mrays),
        ]);
    }
    let header = strings(&[
        "bunnies",
        "triangles",
        "GPU static Mrays/s",
        "GPU moving Mrays/s",
        "GPU static / moving",
        "CPU static Mrays/s",
        "CPU moving Mrays/s",
        "CPU static / moving",
    ]);
    md.push_str(&md_table(&header, &out));
    if let (Some(first), Some(last)) = (slowdowns.first(), slowdowns.last()) {
        if last.0 > first.0 {
            let dominated = last.1 > 2.0 * first.1 || last.2 > 2.0 * first.2;
            let _ = writeln!(
                md,
                "\nAt {} instances the moving scene takes {:.2}× the time of the same triangles static on the GPU ({:.2}× on the CPU), \
                 against {:.2}× ({:.2}×) at {}: {}",
                last.0,
                last.1,
                last.2,
                first.1,
                first.2,
                first.0,
                if dominated {
                    "the cost still grows with the count: each instance a ray meets is one more traversal (the top level \
                     over the instance boxes, then that instance's own tree, with its ray transformed), where the static \
                     copies share one tree."
                } else {
                    "the top level over the instance boxes keeps the cost from growing with the count (a ray tests about \
                     log₂ N boxes, not N)."
                }
            );
        }
    }
}

/// The motion-bounds table.
fn bounds_table(md: &mut String, rows: &[ObjectCostRow]) {
    let b: Vec<&ObjectCostRow> = rows.iter().filter(|r| r.table == "motion bounds").collect();
    let Some(still) = b.iter().find(|r| r.case == "static") else {
        return;
    };
    let out: Vec<Vec<String>> = b
        .iter()
        .map(|r| {
            vec![
                r.case.clone(),
                r.box_volume_ratio.map_or("—".into(), sig),
                sig(r.gpu_mrays),
                format!("{:.2}×", r.gpu_mrays / still.gpu_mrays),
                sig(r.cpu_mrays),
                format!("{:.2}×", r.cpu_mrays / still.cpu_mrays),
            ]
        })
        .collect();
    let header = strings(&[
        "bunny",
        "box volume / static box",
        "GPU Mrays/s",
        "GPU vs static",
        "CPU Mrays/s",
        "CPU vs static",
    ]);
    md.push_str(&md_table(&header, &out));
}

/// What the `at rest` row measures and what was found about it (issue 10).
const FIXED_COST: &str = "\nThe `at rest` row is the instance path's fixed cost on the GPU (the same triangles, the same box). \
Before the top level it was 0.45× the static rate here (the committed run of 2026-12-15 09:46 UTC, commit 0391948). \
Found by disabling one part at a time in a temporary shader override and timing the two rows side by side, it had \
three parts, largest first: (1) the level loop: every ray traversed the static tree (one empty root node when \
the scene has no static triangles) and then the instance through a loop around the one `traverse` call site, \
which llvmpipe compiles into a slower traversal than the static kernel's single call; (2) the hit's surface: \
`surface_at` scanned every instance record and looked the table up again, loading both matrices of an entry to \
use one; (3) the table lookup and the ray's transform into object space, about a tenth. Fixed: the static \
tree is a leaf of the top level only when it has triangles; `surface_at` finds the instance by binary search and \
reads only world_from_object (the walk reads only object_from_world). Left: (3), which is the price of moving \
at all, and the kernel's larger code.\n";

/// The failures of the section's parts, each with why.
pub(crate) fn failures(o: &ObjectResults) -> Vec<String> {
    let mut f = Vec::new();
    if let Err(e) = &o.errors {
        f.push(format!("moving objects (error sweep): {e}"));
    }
    if let Some(Err(e)) = &o.cost {
        f.push(format!("moving objects (cost): {e}"));
    }
    f
}

/// `## Moving objects`: the error sweep, then the cost tables, or why each did not run.
pub(crate) fn markdown(o: &ObjectResults, dev: &str) -> String {
    let mut md = String::new();
    let _ = writeln!(md, "## Moving objects (issue 10)\n");
    let _ = writeln!(
        md,
        "### Object tables: error against N\n\nThe bunny's box 6 units before a still 640×480 camera (fov 40°): a translation by 1 unit, \
         a 360° spin about y in four keys, a scaling ×3, under every scheme that accepts the path. `bound px` is \
         `CameraTable::object_error_bound` through the pixel budget of `CameraDesc::object_budget`; `measured px` is the \
         exact f64 path against the table's lookup at the box's 8 corners at {} uniform times (odd, so off the bound's samples), \
         through the same budget. `auto N` is what `CameraDesc::object_table` picks for the default 0.05 px (at most 4096 entries). \
         A look-at carries no scale, so `lookat-lerp` places the bunny at scale 1, ten times its keys' size: its scaling is \
         static (N = 1) and its spin reaches the camera (∞ px: no table meets a budget through the eye). The full sweep is in \
         `objects_error.csv`.\n",
        o.times
    );
    match &o.errors {
        Ok(rows) => error_table(&mut md, rows, &o.shown),
        Err(e) => {
            let _ = writeln!(md, "**Failed**: {e}");
        }
    }
    let f = &o.frame;
    let _ = writeln!(
        md,
        "\n### The cost of instancing and of motion bounds\n\nPrimary rays, {}×{}×{} spp, on the GPU ({dev}) and the CPU reference ({} threads), \
         the cases interleaved round after round, best frame of each; ratios within one run (the CPU reference's wall time is seen in 20 ms steps by its progress loop). Instancing: the bunny (3674 triangles) \
         as 1, 10 and 100 copies on a grid, each moving in its own straight line by a tenth of its cell (one shared object-space \
         tree, a box each, under a top level: a median-split binary tree over the boxes, walked without a stack), against the same copies at their opening position merged into the static \
         tree. Motion bounds: one large bunny static (in the world tree), at rest as an instance (moving by 1e-6: the instance path's own cost with the static box), translating by 0.5, and spinning 360° in four keys (its box is the swept \
         box: the union of the object's box over its table's entries, as the tracer tests it). Figures in `objects_cost.csv`.\n",
        f.width,
        f.height,
        f.spp,
        std::thread::available_parallelism().map_or(1, |n| n.get())
    );
    match &o.cost {
        None => {
            let _ = writeln!(md, "Not measured (--skip-gpu).");
        }
        Some(Err(e)) => {
            let _ = writeln!(md, "**Failed**: {e}");
        }
        Some(Ok(rows)) => {
            instancing_table(&mut md, rows);
            md.push('\n');
            bounds_table(&mut md, rows);
            md.push_str(FIXED_COST);
        }
    }
    md
}

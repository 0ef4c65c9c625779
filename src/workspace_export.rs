//! Files of the wrench-feasible workspace, as `cdpr workspace --out FILE.ply` and the viewer's
//! *Export* write them.
//!
//! PLY: ASCII, one vertex per feasible grid point with its position (m), its capacity margin (N)
//! and its colour (the margin's viridis colour, [`margin_color`]). [`ply_header`] is the header
//! (it needs the vertex count, so the command line streams the vertices to a side file first);
//! [`push_ply_vertex`] appends one vertex line with fixed-point numbers
//! ([`crate::fixed_text::push_fixed`]: 6 decimals for positions, 4 for the margin); [`ply_bytes`]
//! is a whole file in memory, for a result already computed (the viewer's).
//!
//! CSV of the feasible points ([`feasible_csv_bytes`], the viewer's *Export* to a `.csv` name):
//! the header `x,y,z,margin` and one row per feasible point with the same numbers as the PLY.
//! (`cdpr workspace --out FILE.csv` writes every grid point with all its columns; the viewer keeps
//! only the feasible points of its result.)

use std::io::Write;

use crate::fixed_text::push_fixed;
use crate::palette::margin_color;

/// The header for `vertices` points of `robot`'s workspace, ending with its newline.
pub fn ply_header(robot: &str, vertices: usize) -> String {
    format!(
        "ply\nformat ascii 1.0\ncomment cdpr wrench-feasible workspace of {robot}, margin in N\nelement vertex {vertices}\nproperty float x\nproperty float y\nproperty float z\nproperty float margin\nproperty uchar red\nproperty uchar green\nproperty uchar blue\nend_header\n"
    )
}

/// The colour of a feasible point where something collides with the room's obstacles (red, off
/// the margin's viridis scale).
pub const COLLISION_COLOR: [u8; 4] = [226, 58, 46, 255];

/// Appends the vertex line (with its newline) of the point `p` (m) with `margin` (N), coloured on
/// the scale `margin_scale` (N).
pub fn push_ply_vertex(line: &mut Vec<u8>, p: [f64; 3], margin: f64, margin_scale: f64) {
    push_ply_vertex_colored(line, p, margin, margin_color(margin, margin_scale));
}

/// [`push_ply_vertex`] in a given colour.
pub fn push_ply_vertex_colored(line: &mut Vec<u8>, p: [f64; 3], margin: f64, color: [u8; 4]) {
    let [r, g, b, _] = color;
    for v in p {
        push_fixed(line, v, 6);
        line.push(b' ');
    }
    push_fixed(line, margin, 4);
    // Writing into a Vec cannot fail.
    let _ = writeln!(line, " {r} {g} {b}");
}

/// A whole PLY file of `points` (positions, m, and margins, N) of `robot`'s workspace.
pub fn ply_bytes(robot: &str, points: &[([f64; 3], f64)], margin_scale: f64) -> Vec<u8> {
    let mut out = ply_header(robot, points.len()).into_bytes();
    for (p, m) in points {
        push_ply_vertex(&mut out, *p, *m, margin_scale);
    }
    out
}

/// The header of [`feasible_csv_bytes`].
pub const FEASIBLE_CSV_HEADER: &str = "x,y,z,margin\n";

/// A CSV file of `points` (positions, m, and margins, N): [`FEASIBLE_CSV_HEADER`], then one row a
/// point, positions with 6 decimals and the margin with 4 (as in the PLY).
pub fn feasible_csv_bytes(points: &[([f64; 3], f64)]) -> Vec<u8> {
    let mut out = FEASIBLE_CSV_HEADER.as_bytes().to_vec();
    for (p, m) in points {
        for v in p {
            push_fixed(&mut out, *v, 6);
            out.push(b',');
        }
        push_fixed(&mut out, *m, 4);
        out.push(b'\n');
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_ply_file_has_its_count_and_one_line_a_point() {
        let text = String::from_utf8(ply_bytes(
            "seed8",
            &[([0.5, -0.25, 1.0], 120.0), ([0.0, 0.0, 2.0], 0.0)],
            200.0,
        ))
        .expect("utf-8");
        let (header, body) = text.split_once("end_header\n").expect("a header");
        assert!(header.contains("element vertex 2\n"), "{header}");
        assert!(header.contains("workspace of seed8"));
        let lines: Vec<&str> = body.lines().collect();
        let [r, g, b, _] = margin_color(120.0, 200.0);
        assert_eq!(
            lines[0],
            format!("0.500000 -0.250000 1.000000 120.0000 {r} {g} {b}")
        );
        assert_eq!(lines.len(), 2);
    }

    #[test]
    fn a_feasible_csv_has_its_header_and_the_ply_numbers() {
        let points = [([0.5, -1.25, 2.0], 123.45678), ([0.0000004, 3.0, 0.1], 0.5)];
        let csv = String::from_utf8(feasible_csv_bytes(&points)).expect("utf8");
        assert_eq!(
            csv,
            "x,y,z,margin\n0.500000,-1.250000,2.000000,123.4568\n0.000000,3.000000,0.100000,0.5000\n"
        );
        let ply = String::from_utf8(ply_bytes("seed8", &points, 100.0)).expect("utf8");
        let (_, body) = ply.split_once("end_header\n").expect("PLY");
        for (row, vertex) in csv.lines().skip(1).zip(body.lines()) {
            let a: Vec<&str> = row.split(',').collect();
            let b: Vec<&str> = vertex.split(' ').take(4).collect();
            assert_eq!(a, b);
        }
    }
}

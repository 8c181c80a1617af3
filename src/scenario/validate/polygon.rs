//! Simplicity of polygon obstacles: no repeated vertices, no crossing or touching
//! non-adjacent edges, no adjacent edges folding back, non-zero area.

/// Why a polygon with finite vertices is not simple, if it is not.
pub(super) fn defect(v: &[[f64; 2]]) -> Option<String> {
    let n = v.len();
    let edge = |k: usize| (v[k], v[(k + 1) % n]);
    for k in 0..n {
        let (a, b) = edge(k);
        if a == b {
            return Some(format!("vertices {k} and {} coincide", (k + 1) % n));
        }
    }
    for k in 0..n {
        for m in k + 1..n {
            let (a, b) = edge(k);
            let (c, d) = edge(m);
            let adjacent = m == k + 1 || (k == 0 && m == n - 1);
            let touching = if adjacent {
                // Adjacent edges share one vertex; they must not fold back onto each other.
                let shared = if m == k + 1 { b } else { a };
                let (p, q) = if m == k + 1 { (a, d) } else { (b, c) };
                cross(shared, p, q) == 0.0 && dot(shared, p, q) > 0.0
            } else {
                segments_intersect(a, b, c, d)
            };
            if touching {
                return Some(format!(
                    "edges {k}–{} and {m}–{} intersect: the polygon must be simple (not self-intersecting)",
                    (k + 1) % n,
                    (m + 1) % n
                ));
            }
        }
    }
    let area2: f64 = (0..n)
        .map(|k| v[k][0] * v[(k + 1) % n][1] - v[(k + 1) % n][0] * v[k][1])
        .sum();
    (area2 == 0.0).then(|| "the polygon has zero area".to_string())
}

/// (p − o) × (q − o).
fn cross(o: [f64; 2], p: [f64; 2], q: [f64; 2]) -> f64 {
    (p[0] - o[0]) * (q[1] - o[1]) - (p[1] - o[1]) * (q[0] - o[0])
}

/// (p − o) · (q − o).
fn dot(o: [f64; 2], p: [f64; 2], q: [f64; 2]) -> f64 {
    (p[0] - o[0]) * (q[0] - o[0]) + (p[1] - o[1]) * (q[1] - o[1])
}

/// Whether closed segments ab and cd share a point (touching counts).
fn segments_intersect(a: [f64; 2], b: [f64; 2], c: [f64; 2], d: [f64; 2]) -> bool {
    let on = |p: [f64; 2], q: [f64; 2], r: [f64; 2]| {
        r[0] >= p[0].min(q[0])
            && r[0] <= p[0].max(q[0])
            && r[1] >= p[1].min(q[1])
            && r[1] <= p[1].max(q[1])
    };
    let (d1, d2) = (cross(c, d, a), cross(c, d, b));
    let (d3, d4) = (cross(a, b, c), cross(a, b, d));
    if ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0))
        && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0))
    {
        return true;
    }
    (d1 == 0.0 && on(c, d, a))
        || (d2 == 0.0 && on(c, d, b))
        || (d3 == 0.0 && on(a, b, c))
        || (d4 == 0.0 && on(a, b, d))
}

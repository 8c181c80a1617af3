//! The grid-size refusal in a server's terms (issue 31.6): validation bounds cells_x ×
//! cells_y at [`MAX_CELLS`] whatever runs it, so a grid over that on a server with a lower
//! limit (`CHUTEFLOW_MAX_CELLS`) was told of the validation's bound, not of the server's.

use super::{FieldError, MAX_CELLS};

/// `errors` of parsing `json`, the refusal of its grid (if any) citing `max_cells`, the
/// limit of the server that parsed it, when that is the lower one.
pub fn cite_server_limit(
    mut errors: Vec<FieldError>,
    json: &serde_json::Value,
    max_cells: usize,
) -> Vec<FieldError> {
    let d = &json["domain"];
    let (Some(x), Some(y)) = (d["cells_x"].as_u64(), d["cells_y"].as_u64()) else {
        return errors;
    };
    if max_cells >= MAX_CELLS {
        return errors;
    }
    let bound = format!("exceeds {MAX_CELLS} cells");
    for e in errors
        .iter_mut()
        .filter(|e| e.pointer == "/domain" && e.reason.ends_with(&bound))
    {
        e.reason = format!(
            "cells_x × cells_y = {x} × {y} exceeds this server's limit of {max_cells} cells"
        );
    }
    errors
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn a_huge_grid_cites_the_servers_limit() {
        let json = json!({ "domain": { "cells_x": 100_000, "cells_y": 10_000 } });
        let errors = crate::scenario::parse_scenario(&json).unwrap_err().0;
        let cited = cite_server_limit(errors.clone(), &json, 4_000_000);
        let cells: Vec<&FieldError> = cited.iter().filter(|e| e.pointer == "/domain").collect();
        assert_eq!(cells.len(), 1, "{cited:?}");
        assert_eq!(
            cells[0].reason,
            "cells_x × cells_y = 100000 × 10000 exceeds this server's limit of 4000000 cells"
        );
        // A server allowing the validation's bound or more keeps its words.
        assert_eq!(cite_server_limit(errors.clone(), &json, MAX_CELLS), errors);
    }
}

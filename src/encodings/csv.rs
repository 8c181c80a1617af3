//! Tables as CSV (RFC 4180): a header row, then one row per record; numbers in their
//! shortest round-trip form, empty cells where there is no value, text quoted when it must
//! be. The one CSV writer of the service and the offline commands.

/// One cell of a table.
#[derive(Debug, Clone, PartialEq)]
pub enum Cell {
    Empty,
    Integer(i64),
    /// Written in the shortest form that reads back exactly (`0.057008`, `1e-10`); a
    /// non-finite number is an empty cell.
    Number(f64),
    Text(String),
}

impl From<Option<f64>> for Cell {
    fn from(x: Option<f64>) -> Cell {
        x.map_or(Cell::Empty, Cell::Number)
    }
}

impl Cell {
    fn write(&self, out: &mut String) {
        match self {
            Cell::Empty => {}
            Cell::Integer(i) => out.push_str(&i.to_string()),
            Cell::Number(x) => {
                if let Some(n) = serde_json::Number::from_f64(*x) {
                    out.push_str(&n.to_string());
                }
            }
            Cell::Text(s) => {
                if s.contains([',', '"', '\n', '\r']) {
                    out.push('"');
                    out.push_str(&s.replace('"', "\"\""));
                    out.push('"');
                } else {
                    out.push_str(s);
                }
            }
        }
    }
}

/// A table: named columns and rows of cells.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Table {
    pub columns: Vec<String>,
    pub rows: Vec<Vec<Cell>>,
}

impl Table {
    pub fn new(columns: Vec<String>) -> Table {
        Table {
            columns,
            rows: Vec::new(),
        }
    }

    /// Appends a row (as many cells as columns).
    pub fn push(&mut self, row: Vec<Cell>) {
        debug_assert_eq!(row.len(), self.columns.len(), "row width");
        self.rows.push(row);
    }

    /// The table as CSV text, lines ended by `\n`.
    pub fn to_csv(&self) -> String {
        let mut out = String::new();
        let header: Vec<Cell> = self.columns.iter().cloned().map(Cell::Text).collect();
        for row in std::iter::once(&header).chain(&self.rows) {
            for (k, cell) in row.iter().enumerate() {
                if k > 0 {
                    out.push(',');
                }
                cell.write(&mut out);
            }
            out.push('\n');
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_empty_cells_and_quoting() {
        let mut t = Table::new(vec!["time_s".into(), "name, with comma".into()]);
        t.push(vec![
            Cell::Number(0.057008),
            Cell::Text("say \"hi\"".into()),
        ]);
        t.push(vec![Cell::Number(1e-10), Cell::Empty]);
        t.push(vec![Cell::Number(f64::NAN), Cell::Integer(-3)]);
        assert_eq!(
            t.to_csv(),
            "time_s,\"name, with comma\"\n0.057008,\"say \"\"hi\"\"\"\n1e-10,\n,-3\n"
        );
        assert_eq!(Table::new(vec!["a".into()]).to_csv(), "a\n");
    }

    #[test]
    fn numbers_read_back_exactly() {
        for x in [0.1 + 0.2, 1.0 / 3.0, 6.02e23, -2.5e-300] {
            let mut t = Table::new(vec!["x".into()]);
            t.push(vec![Cell::Number(x)]);
            let text = t.to_csv();
            let value: f64 = text.lines().nth(1).unwrap().parse().unwrap();
            assert_eq!(value, x);
        }
    }
}

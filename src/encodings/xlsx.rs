//! Tables as XLSX workbooks (rust_xlsxwriter): the same cells as the CSV ([`super::csv`]),
//! numbers as numbers (not text), `true`/`false` as booleans, text as text; headers with
//! names and units from the table of quantities ([`Quantity::of_column`]); a second
//! sheet with the provenance and which column each header is.

use rust_xlsxwriter::{Format, Workbook, XlsxError};

use super::Quantity;
use super::csv::{Cell, Table};

/// Errors of writing a workbook.
#[derive(Debug, thiserror::Error)]
#[error("writing the XLSX workbook failed: {0}")]
pub struct WorkbookError(#[from] XlsxError);

/// The table as an XLSX workbook: sheet `results` (a header row of names and units, then a
/// row per record, the header frozen) and sheet `provenance` (`about`'s (key, value) rows,
/// then each column's header, name and units).
pub fn table_xlsx(table: &Table, about: &[(String, String)]) -> Result<Vec<u8>, WorkbookError> {
    let mut book = Workbook::new();
    let bold = Format::new().set_bold().set_text_wrap();
    let sheet = book.add_worksheet();
    sheet.set_name("results")?;
    for (c, name) in table.columns.iter().enumerate() {
        let c = c as u16;
        let header = Quantity::of_column(name).heading();
        sheet.write_string_with_format(0, c, &header, &bold)?;
        sheet.set_column_width(c, (header.chars().count() as f64 * 0.6).clamp(8.0, 28.0))?;
    }
    sheet.set_freeze_panes(1, 0)?;
    for (r, row) in table.rows.iter().enumerate() {
        let r = r as u32 + 1;
        for (c, cell) in row.iter().enumerate() {
            let c = c as u16;
            match cell {
                Cell::Empty => {}
                Cell::Integer(i) => {
                    sheet.write_number(r, c, *i as f64)?;
                }
                // A non-finite number is an empty cell, as in the CSV.
                Cell::Number(x) if x.is_finite() => {
                    sheet.write_number(r, c, *x)?;
                }
                Cell::Number(_) => {}
                Cell::Text(s) if s == "true" || s == "false" => {
                    sheet.write_boolean(r, c, s == "true")?;
                }
                Cell::Text(s) => {
                    sheet.write_string(r, c, s)?;
                }
            }
        }
    }
    let sheet = book.add_worksheet();
    sheet.set_name("provenance")?;
    sheet.set_column_width(0, 36)?;
    sheet.set_column_width(1, 60)?;
    let mut r = 0;
    for (key, value) in about {
        sheet.write_string_with_format(r, 0, key, &bold)?;
        sheet.write_string(r, 1, value)?;
        r += 1;
    }
    r += 1;
    for (k, text) in ["header", "column", "units"].iter().enumerate() {
        sheet.write_string_with_format(r, k as u16, *text, &bold)?;
    }
    for name in &table.columns {
        r += 1;
        let q = Quantity::of_column(name);
        sheet.write_string(r, 0, q.heading())?;
        sheet.write_string(r, 1, name)?;
        sheet.write_string(r, 2, q.units)?;
    }
    Ok(book.save_to_buffer()?)
}

#[cfg(test)]
mod tests {
    use super::*;
    use calamine::{Data, Reader, Xlsx};

    #[test]
    fn the_workbook_reads_back_as_the_table() {
        let mut t = Table::new(
            ["index", "/slope_deg", "force_x_n", "warnings", "reused"]
                .map(String::from)
                .to_vec(),
        );
        t.push(vec![
            Cell::Integer(0),
            Cell::Number(35.0),
            Cell::Number(0.09000000000000001),
            Cell::Text("thin_inflow not_steady".into()),
            Cell::Text("false".into()),
        ]);
        t.push(vec![
            Cell::Integer(1),
            Cell::Number(34.0),
            Cell::Number(f64::NAN),
            Cell::Empty,
            Cell::Text("true".into()),
        ]);
        let bytes = table_xlsx(&t, &[("version".into(), "1.2.3".into())]).unwrap();
        let mut book = Xlsx::new(std::io::Cursor::new(bytes)).unwrap();
        let sheet = book.worksheet_range("results").unwrap();
        let rows: Vec<Vec<Data>> = sheet.rows().map(|r| r.to_vec()).collect();
        assert_eq!(rows[0][2], Data::String("force on obstacle F_x (N)".into()));
        assert_eq!(rows[0][1], Data::String("slope angle ζ (°)".into()));
        // Numbers bit for bit, as numbers.
        assert_eq!(rows[1][2], Data::Float(0.09000000000000001));
        assert_eq!(rows[1][0], Data::Float(0.0));
        assert_eq!(rows[1][3], Data::String("thin_inflow not_steady".into()));
        assert_eq!(rows[1][4], Data::Bool(false));
        assert_eq!(rows[2][2], Data::Empty);
        let about = book.worksheet_range("provenance").unwrap();
        assert_eq!(about.get_value((0, 1)), Some(&Data::String("1.2.3".into())));
    }
}

//! Numeric CSV tables with a header row: the storage of demonstrations and DMP rollouts.
//! Errors name the file, the line and the column.

use std::fmt::Write as _;
use std::path::Path;

/// Why a table could not be read or written.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TableError {
    /// The file could not be read or written.
    #[error("{path}: {message}")]
    Io {
        /// The file's path.
        path: String,
        /// The operating system's error.
        message: String,
    },
    /// One cell (or a row's cell count) is wrong. `line` is 1-based in the file (the header
    /// is line 1).
    #[error("{source_name}:{line}: column `{column}`: {message}")]
    Cell {
        /// The file path or the `source` name the table was given.
        source_name: String,
        /// 1-based file line of the row.
        line: usize,
        /// Column name of the cell.
        column: String,
        /// What is wrong with it.
        message: String,
    },
    /// The table as a whole is wrong: empty file, bad header, missing column, or a column
    /// whose values fail a check.
    #[error("{source_name}: {message}")]
    Format {
        /// The file path or the `source` name the table was given.
        source_name: String,
        /// What is wrong.
        message: String,
    },
}

/// Named numeric columns of equal length.
#[derive(Clone, Debug, PartialEq)]
pub struct Table {
    names: Vec<String>,
    columns: Vec<Vec<f64>>,
    /// File line of each data row, for errors found after parsing.
    lines: Vec<usize>,
    source: String,
}

impl Table {
    /// An empty table with these column names; `source` names it in errors.
    pub fn new(names: Vec<String>, source: &str) -> Self {
        let columns = vec![Vec::new(); names.len()];
        Table {
            names,
            columns,
            lines: Vec::new(),
            source: source.to_string(),
        }
    }

    /// Reads and parses the CSV file at `path` (see [`Table::parse`]); errors name the path.
    pub fn read(path: &Path) -> Result<Table, TableError> {
        let text = std::fs::read_to_string(path).map_err(|e| TableError::Io {
            path: path.display().to_string(),
            message: e.to_string(),
        })?;
        Table::parse(&text, &path.display().to_string())
    }

    /// Parses CSV text: a header row of column names, then one row of numbers per line.
    /// Blank lines and lines starting with `#` are skipped.
    pub fn parse(text: &str, source: &str) -> Result<Table, TableError> {
        let mut lines = text
            .lines()
            .enumerate()
            .map(|(i, l)| (i + 1, l.trim()))
            .filter(|(_, l)| !l.is_empty() && !l.starts_with('#'));
        let (_, header) = lines.next().ok_or_else(|| TableError::Format {
            source_name: source.to_string(),
            message: "empty file: expected a header row".into(),
        })?;
        let names: Vec<String> = header.split(',').map(|s| s.trim().to_string()).collect();
        for (i, n) in names.iter().enumerate() {
            if n.is_empty() || n.parse::<f64>().is_ok() {
                return Err(TableError::Format {
                    source_name: source.to_string(),
                    message: format!("header column {} is `{n}`: expected a column name", i + 1),
                });
            }
            if names[..i].contains(n) {
                return Err(TableError::Format {
                    source_name: source.to_string(),
                    message: format!("column `{n}` appears twice in the header"),
                });
            }
        }
        let mut table = Table::new(names, source);
        for (line, row) in lines {
            let cells: Vec<&str> = row.split(',').collect();
            if cells.len() != table.names.len() {
                return Err(TableError::Cell {
                    source_name: source.to_string(),
                    line,
                    column: table
                        .names
                        .get(cells.len().min(table.names.len() - 1))
                        .cloned()
                        .unwrap_or_default(),
                    message: format!(
                        "{} values, the header has {}",
                        cells.len(),
                        table.names.len()
                    ),
                });
            }
            for (c, cell) in cells.iter().enumerate() {
                let v: f64 = cell.trim().parse().map_err(|_| TableError::Cell {
                    source_name: source.to_string(),
                    line,
                    column: table.names[c].clone(),
                    message: format!("cannot read `{}` as a number", cell.trim()),
                })?;
                if !v.is_finite() {
                    return Err(TableError::Cell {
                        source_name: source.to_string(),
                        line,
                        column: table.names[c].clone(),
                        message: format!("`{}` is not a finite number", cell.trim()),
                    });
                }
                table.columns[c].push(v);
            }
            table.lines.push(line);
        }
        Ok(table)
    }

    /// Appends a row (one value per column, in order).
    pub fn push_row(&mut self, row: &[f64]) {
        self.lines.push(self.rows() + 2);
        for (col, v) in self.columns.iter_mut().zip(row) {
            col.push(*v);
        }
    }

    /// Column names, in header order.
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// Number of data rows.
    pub fn rows(&self) -> usize {
        self.columns.first().map_or(0, Vec::len)
    }

    /// The values of column `name`, `None` when there is none (see [`Table::require`]).
    pub fn column(&self, name: &str) -> Option<&[f64]> {
        self.names
            .iter()
            .position(|n| n == name)
            .map(|i| self.columns[i].as_slice())
    }

    /// The column `name`, or an error naming the file and the columns it has.
    pub fn require(&self, name: &str) -> Result<&[f64], TableError> {
        self.column(name).ok_or_else(|| TableError::Format {
            source_name: self.source.clone(),
            message: format!(
                "no column `{name}` (the header has: {})",
                self.names.join(",")
            ),
        })
    }

    /// An error about data row `row` (0-based; `None`: the column as a whole).
    pub fn error_at(&self, row: Option<usize>, column: &str, message: String) -> TableError {
        match row {
            Some(r) => TableError::Cell {
                source_name: self.source.clone(),
                line: self.lines.get(r).copied().unwrap_or(r + 2),
                column: column.to_string(),
                message,
            },
            None => TableError::Format {
                source_name: self.source.clone(),
                message: format!("column `{column}`: {message}"),
            },
        }
    }

    /// The table as CSV text. Numbers are written with Rust's shortest round-trip format, so
    /// reading the file back gives the same values bit for bit.
    pub fn to_csv(&self) -> String {
        let mut out = self.names.join(",");
        out.push('\n');
        for r in 0..self.rows() {
            for (c, col) in self.columns.iter().enumerate() {
                if c > 0 {
                    out.push(',');
                }
                let _ = write!(out, "{}", col[r]);
            }
            out.push('\n');
        }
        out
    }

    /// Writes the table; the file appears complete or not at all (written beside, then renamed).
    pub fn write(&self, path: &Path) -> Result<(), TableError> {
        let io = |e: std::io::Error| TableError::Io {
            path: path.display().to_string(),
            message: e.to_string(),
        };
        let tmp = path.with_extension("csv.partial");
        std::fs::write(&tmp, self.to_csv()).map_err(io)?;
        std::fs::rename(&tmp, path).map_err(io)
    }
}

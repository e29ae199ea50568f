//! Parsing the text that LAMMPS `fix ave/chunk ... file` writes for 1D bins.

use super::ChunkBlock;
use crate::VerifyError;

/// Parses `fix ave/chunk` output: leading `#` comment lines (LAMMPS writes three; if the
/// third names the columns, exactly one `Coord` column is required), then blocks of a header
/// `timestep number-of-chunks total-count` followed by that many rows
/// `chunk coord ncount v1 v2 …`. Every row must have the same number of values. Blank lines
/// are skipped. Errors name the line number and what was expected there.
pub fn read_lammps_chunk(text: &str) -> Result<Vec<ChunkBlock>, VerifyError> {
    let mut lines = text
        .lines()
        .enumerate()
        .map(|(index, line)| (index + 1, line.trim()))
        .filter(|(_, line)| !line.is_empty())
        .peekable();
    while let Some((number, line)) = lines.next_if(|(_, line)| line.starts_with('#')) {
        let names: Vec<&str> = line.trim_start_matches('#').split_whitespace().collect();
        let coordinate_columns = names
            .iter()
            .filter(|name| name.starts_with("Coord"))
            .count();
        if coordinate_columns > 1 {
            return Err(VerifyError::Parse {
                line: number,
                expected: "1D bins (one Coord column)".to_string(),
                found: line.to_string(),
            });
        }
    }
    let mut blocks = Vec::new();
    let mut value_columns: Option<usize> = None;
    while let Some((number, line)) = lines.next() {
        let header: Vec<&str> = line.split_whitespace().collect();
        let expected_header = "a block header `timestep number-of-chunks total-count`";
        let parse_error = || VerifyError::Parse {
            line: number,
            expected: expected_header.to_string(),
            found: line.to_string(),
        };
        let [timestep, chunks, _total] = header.as_slice() else {
            return Err(parse_error());
        };
        let timestep: u64 = timestep.parse().map_err(|_| parse_error())?;
        let chunks: usize = chunks.parse().map_err(|_| parse_error())?;
        let mut block = ChunkBlock {
            timestep,
            coordinates: Vec::with_capacity(chunks),
            counts: Vec::with_capacity(chunks),
            values: Vec::new(),
        };
        for row in 0..chunks {
            let Some((row_number, row_line)) = lines.next() else {
                return Err(VerifyError::Parse {
                    line: text.lines().count() + 1,
                    expected: format!(
                        "{} more chunk rows of the block at timestep {timestep}",
                        chunks - row
                    ),
                    found: "end of input".to_string(),
                });
            };
            let fields: Vec<&str> = row_line.split_whitespace().collect();
            let columns = *value_columns.get_or_insert(fields.len().saturating_sub(3));
            if fields.len() < 4 || fields.len() != columns + 3 {
                return Err(VerifyError::Parse {
                    line: row_number,
                    expected: format!(
                        "a chunk row `chunk coord ncount` and {} value(s)",
                        columns.max(1)
                    ),
                    found: row_line.to_string(),
                });
            }
            let numbers: Vec<f64> = fields[1..]
                .iter()
                .map(|field| field.parse::<f64>())
                .collect::<Result<_, _>>()
                .map_err(|_| VerifyError::Parse {
                    line: row_number,
                    expected: "numbers after the chunk index".to_string(),
                    found: row_line.to_string(),
                })?;
            if block.values.is_empty() {
                block.values = vec![Vec::with_capacity(chunks); columns];
            }
            block.coordinates.push(numbers[0]);
            block.counts.push(numbers[1]);
            for (column, &value) in numbers[2..].iter().enumerate() {
                block.values[column].push(value);
            }
        }
        blocks.push(block);
    }
    Ok(blocks)
}

#[cfg(test)]
mod tests {
    use super::*;

    const SAMPLE: &str = "\
# Chunk-averaged data for fix prof and group fluid
# Timestep Number-of-chunks Total-count
# Chunk Coord1 Ncount vx vy
0 2 40
  1 0.25 20 0 0
  2 0.75 20 0 0
240 2 40
  1 0.25 20 1.5e-6 -2e-9
  2 0.75 0 0 0
";

    #[test]
    fn chunk_blocks_are_parsed_in_order() {
        let blocks = read_lammps_chunk(SAMPLE).expect("valid");
        assert_eq!(blocks.len(), 2);
        assert_eq!(blocks[1].timestep, 240);
        assert_eq!(blocks[1].coordinates, vec![0.25, 0.75]);
        assert_eq!(blocks[1].counts, vec![20.0, 0.0]);
        assert_eq!(blocks[1].values, vec![vec![1.5e-6, 0.0], vec![-2e-9, 0.0]]);
        // The empty second chunk is not a measurement.
        assert_eq!(blocks[1].profile(0), vec![(0.25, 1.5e-6)]);
        assert!(blocks[1].profile(5).is_empty());
    }

    #[test]
    fn a_truncated_block_names_what_is_missing() {
        let truncated = &SAMPLE[..SAMPLE.len() - "  2 0.75 0 0 0\n".len()];
        let error = read_lammps_chunk(truncated).expect_err("missing row");
        assert!(
            error
                .to_string()
                .contains("1 more chunk rows of the block at timestep 240"),
            "{error}"
        );
    }

    #[test]
    fn malformed_rows_name_their_line() {
        let bad_value = SAMPLE.replace("1.5e-6", "fast");
        assert!(matches!(
            read_lammps_chunk(&bad_value),
            Err(VerifyError::Parse { line: 8, .. })
        ));
        let short_row = SAMPLE.replace("  1 0.25 20 1.5e-6 -2e-9", "  1 0.25 20 1.5e-6");
        assert!(matches!(
            read_lammps_chunk(&short_row),
            Err(VerifyError::Parse { line: 8, .. })
        ));
        let bad_header = SAMPLE.replace("240 2 40", "240 two 40");
        let error = read_lammps_chunk(&bad_header).expect_err("bad header");
        assert!(
            error
                .to_string()
                .starts_with("line 7: expected a block header"),
            "{error}"
        );
        let two_d = SAMPLE.replace("Coord1 Ncount", "Coord1 Coord2 Ncount");
        assert!(matches!(
            read_lammps_chunk(&two_d),
            Err(VerifyError::Parse { line: 3, .. })
        ));
    }
}

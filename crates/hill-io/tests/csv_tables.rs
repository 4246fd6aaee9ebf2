//! The CSV readers against RFC 4180 and the conventions of the states file: quoting,
//! CRLF, a byte order mark, comments, blank lines, line numbers and column names in errors,
//! and streaming input.

use std::io::Read;

use hill_io::{CsvError, CsvTable, StatesReader};

fn states(text: &str) -> Result<Vec<(u64, [f64; 4], usize)>, CsvError> {
    let mut r = StatesReader::new(text.as_bytes(), &["F_MTC"])?;
    let mut all = Vec::new();
    while let Some(s) = r.next_state()? {
        let i = s.input;
        all.push((s.line, [i.l_ce, i.l_mtc, i.dot_l_mtc, i.q], s.muscle));
    }
    Ok(all)
}

#[test]
fn quoted_headers_and_fields_crlf_bom_comments_and_blank_lines() {
    let text = "\u{feff}# measured states\r\n\"l_CE\",l_MTC,\"dot_l_MTC\" ,q,\"muscle\"\r\n\
                \r\n\"0.09\",0.28,\"-0.1\",0.5,\"extensor\"\r\n# a comment\r\n  \r\n\
                0.085 , 0.27 ,0,1,flexor\r0.08,0.27,0,1,flexor";
    let rows = states(text).unwrap();
    assert_eq!(
        rows,
        vec![
            (4, [0.09, 0.28, -0.1, 0.5], 1),
            (7, [0.085, 0.27, 0.0, 1.0], 0),
            (8, [0.08, 0.27, 0.0, 1.0], 0)
        ]
    );
}

#[test]
fn a_quoted_newline_does_not_shift_later_line_numbers() {
    let text = "name,x\n\"two\nlines\",1\nthree,y\n";
    let mut t = CsvTable::new(text.as_bytes(), "name,x").unwrap();
    assert!(t.next_record().unwrap());
    assert_eq!((t.line(), t.field(0)), (2, "two\nlines"));
    assert!(t.next_record().unwrap());
    assert_eq!(t.line(), 4);
    let e = t.number(1).unwrap_err();
    assert_eq!(e.to_string(), "line 4: `x` = `y` is not a number");
}

#[test]
fn errors_name_their_line_and_column() {
    let h = "l_CE,l_MTC,dot_l_MTC,q\n";
    let e = states(&format!("{h}0.09,0.264,0,0.5\n0.09,abc,0,0.5\n")).unwrap_err();
    assert_eq!(e.to_string(), "line 3: `l_MTC` = `abc` is not a number");
    let e = states(&format!("{h}0.09,0.264,0\n")).unwrap_err();
    assert_eq!(e.to_string(), "line 2: expected 4 fields as in the header (line 1), found 3");
    let e = states("l_CE,l_MTC,dot_l_MTC,q,muscle\n0.09,0.27,0,0.5,biceps\n").unwrap_err();
    assert_eq!(e.to_string(), "line 2: `muscle` = `biceps` must be flexor or extensor");
    let e = states("# c\nl_ce,l_MTC,dot_l_MTC,q\n").unwrap_err();
    assert!(
        e.to_string().starts_with("line 2: unknown column `l_ce`; did you mean `l_CE`?"),
        "{e}"
    );
    let e = states("l_CE,l_MTC,q\n").unwrap_err();
    assert!(e.to_string().starts_with("line 1: missing column `dot_l_MTC`"), "{e}");
    let e = states("l_CE,l_CE,l_MTC,dot_l_MTC,q\n").unwrap_err();
    assert_eq!(e.to_string(), "line 1: column `l_CE` appears twice");
    let e = states("l_CE,,l_MTC,dot_l_MTC,q\n").unwrap_err();
    assert_eq!(e.to_string(), "line 1: empty column name at position 2 of the header");
    let e = states("\n# nothing\n").unwrap_err();
    assert!(matches!(e, CsvError::Empty { .. }), "{e}");
    let e = states("l_CE,l_MTC,dot_l_MTC,q\n0.09,\"0.2\u{0}\",0,1\n").unwrap_err();
    assert_eq!(e.line(), Some(2), "{e}");
    let bad_utf8: &[u8] = b"l_CE,l_MTC,dot_l_MTC,q\n0.09,\xff,0,1\n";
    let mut r = StatesReader::new(bad_utf8, &[]).unwrap();
    let e = r.next_state().unwrap_err();
    assert!(matches!(e, CsvError::Syntax { line: Some(2), .. }), "{e:?}");
}

#[test]
fn passed_over_columns_are_accepted_but_not_read() {
    let text = "l_CE,l_MTC,dot_l_MTC,q,F_MTC\n0.09,0.28,0,0.5,not read\n";
    assert_eq!(states(text).unwrap(), vec![(2, [0.09, 0.28, 0.0, 0.5], 0)]);
    let r = StatesReader::new(text.as_bytes(), &["F_MTC"]).unwrap();
    assert!(r.is_passed_over(4) && !r.is_passed_over(0));
}

/// An endless states file: a header, then the same record forever (never in memory).
struct Endless {
    header: Option<&'static [u8]>,
    record: &'static [u8],
    at: usize,
}

impl Read for Endless {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        let src = self.header.unwrap_or(self.record);
        let n = (src.len() - self.at).min(buf.len());
        buf[..n].copy_from_slice(&src[self.at..self.at + n]);
        self.at += n;
        if self.at == src.len() {
            self.header = None;
            self.at = 0;
        }
        Ok(n)
    }
}

#[test]
fn input_is_streamed_record_by_record() {
    // Reading 10^5 records of an unbounded source works: nothing collects the input.
    let source = Endless {
        header: Some(b"l_CE,l_MTC,dot_l_MTC,q\n"),
        record: b"0.09,0.28,0,0.5\r\n",
        at: 0,
    };
    let mut r = StatesReader::new(source, &[]).unwrap();
    for k in 0..100_000u64 {
        let s = r.next_state().unwrap().unwrap();
        assert_eq!(s.line, k + 2);
    }
}

#[test]
fn a_quoted_field_left_open_at_the_end_keeps_its_line() {
    let mut t = CsvTable::new("x\n\"open\nfield".as_bytes(), "x").unwrap();
    assert!(t.next_record().unwrap());
    assert_eq!(t.line(), 2);
    let t = CsvTable::new("# c\n\"a\nb".as_bytes(), "x").unwrap();
    assert_eq!(t.header_line(), 2);
}

#[test]
fn binary_bytes_are_escaped_in_messages() {
    // The bytes of a binary file read as UTF-8: NUL and escape characters in a name or field.
    let e = states("l_\0CE,l_MTC,dot_l_MTC,q\n").unwrap_err().to_string();
    assert!(e.starts_with("line 1: unknown column `l_\\0CE`; did you mean `l_CE`?"), "{e}");
    let e = states("l_CE,l_MTC,dot_l_MTC,q\n0.09,0.27,0\0\x01,0.5\n").unwrap_err().to_string();
    assert_eq!(e, "line 2: `dot_l_MTC` = `0\\0\\u{1}` is not a number");
    let e = states("l_CE,l_MTC,dot_l_MTC,q,muscle\n0.09,0.27,0,0.5,\x1b[2J\n").unwrap_err();
    let e = e.to_string();
    assert!(e.starts_with("line 2: `muscle` = `\\u{1b}[2J` must be"), "{e}");
    assert!(!e.chars().any(char::is_control), "{e:?}");
}

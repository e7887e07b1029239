//! Demonstration datasets (§III–IV): what a teacher saw and did, one row per control step.
//!
//! On disk a dataset is a CSV file a person opens with `pandas.read_csv`: one header row whose
//! column names carry their units, then one row per step:
//!
//! | column | meaning |
//! |---|---|
//! | `time_s` | simulated time, seconds |
//! | `x_m`, `y_m` | robot position, metres |
//! | `heading_rad` | robot heading, radians (counter-clockwise from +x) |
//! | `d0` … `d7` | raw distance values, 0 (nothing within 80 cm) … 255 (4 cm or closer); `d0` forward, counter-clockwise every 45° |
//! | `c0` … `c7` | camera blocks left to right, 1 where red, else 0 |
//! | `left_steps_s`, `right_steps_s` | the teacher's wheel speeds, e-puck steps/s (±300) |
//! | `event` | what happened at this step, `;`-separated: `collision`, `catch:<target>`, `placed:<object>`, `removed:<object>`, `deferred:<object>` (e.g. `catch:red;placed:red`); empty if nothing |
//!
//! A dataset recorded with other distance sensors than the paper's single rays names them in its
//! distance columns, `d0[lobe]` … `d7[lobe]` (the `--sensors` value), so that `train` knows which
//! sensors a module learns from and refuses to mix them up; plain `d0` … `d7` means single rays
//! (or a file from before the sensors were recorded).
//!
//! Reading validates every cell and names the line and column of the first bad one; writing is
//! atomic.

use std::io::Read;
use std::path::Path;

use modrc_core::controller::{Observation, CAMERA_BLOCKS, DISTANCE_SENSORS};
use modrc_core::normalise::MAX_WHEEL_SPEED;

use crate::atomic::write_atomically;
use crate::error::ToolError;
use crate::record::SensorModel;

/// One control step of a demonstration.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Sample {
    /// Simulated time, s.
    pub time_s: f64,
    /// Position x, m.
    pub x_m: f64,
    /// Position y, m.
    pub y_m: f64,
    /// Heading, rad.
    pub heading_rad: f64,
    /// Raw distance values 0…255.
    pub distances: [f32; DISTANCE_SENSORS],
    /// Camera blocks, 0 or 1.
    pub camera: [f32; CAMERA_BLOCKS],
    /// Left wheel speed, steps/s.
    pub left_steps_s: f32,
    /// Right wheel speed, steps/s.
    pub right_steps_s: f32,
    /// Event label, empty if none.
    pub event: String,
}

impl Sample {
    /// The senses of this step.
    pub fn observation(&self) -> Observation {
        Observation { distances: self.distances, camera: self.camera }
    }

    /// The teacher's wheel speeds in the networks' unit (`/ 300`).
    pub fn speeds_unit(&self) -> [f32; 2] {
        [
            modrc_core::normalise::speed_to_unit(self.left_steps_s),
            modrc_core::normalise::speed_to_unit(self.right_steps_s),
        ]
    }
}

/// A demonstration: samples in time order.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Dataset {
    /// The samples.
    pub samples: Vec<Sample>,
    /// The distance sensors that recorded it (single rays also for a file that does not say).
    pub sensors: SensorModel,
}

/// The header row, in order, of a dataset recorded with `sensors` (`d0[NAME]` … unless single rays).
pub fn header(sensors: SensorModel) -> Vec<String> {
    let mut h: Vec<String> = ["time_s", "x_m", "y_m", "heading_rad"].map(String::from).to_vec();
    h.extend((0..DISTANCE_SENSORS).map(|i| distance_column(i, sensors)));
    h.extend((0..CAMERA_BLOCKS).map(|i| format!("c{i}")));
    h.extend(["left_steps_s", "right_steps_s", "event"].map(String::from));
    h
}

const COLUMNS: usize = 4 + DISTANCE_SENSORS + CAMERA_BLOCKS + 3;

/// The name of distance column `i` in a dataset recorded with `sensors`.
fn distance_column(i: usize, sensors: SensorModel) -> String {
    match sensors {
        SensorModel::SingleRay => format!("d{i}"),
        other => format!("d{i}[{}]", other.name()),
    }
}

impl Dataset {
    /// A dataset of `samples` recorded with the paper's single rays.
    pub fn new(samples: Vec<Sample>) -> Self {
        Self { samples, sensors: SensorModel::SingleRay }
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.samples.len()
    }

    /// Whether there are no samples.
    pub fn is_empty(&self) -> bool {
        self.samples.is_empty()
    }

    /// Reads and validates a dataset file.
    pub fn read_csv(path: &Path) -> Result<Self, ToolError> {
        let file = std::fs::File::open(path).map_err(|e| ToolError::io(path, e))?;
        Self::from_reader(file, path)
    }

    /// Reads a dataset from any reader; `path` names it in errors.
    pub fn from_reader<R: Read>(reader: R, path: &Path) -> Result<Self, ToolError> {
        let bad = |line: u64, column: &str, message: String| ToolError::Dataset {
            path: path.to_owned(),
            line,
            column: column.to_owned(),
            message,
        };
        let mut csv = csv::ReaderBuilder::new().has_headers(false).flexible(true).from_reader(reader);
        let mut records = csv.records();
        let head = match records.next() {
            None => return Err(bad(1, "-", "empty file: expected the header row".into())),
            Some(r) => r.map_err(|e| bad(e.position().map_or(1, |p| p.line()), "-", e.to_string()))?,
        };
        // The first distance column names the sensors; the header must then match them throughout.
        let sensors = match head.get(4).map(str::trim).and_then(|d0| d0.strip_prefix("d0[")?.strip_suffix(']')) {
            None => SensorModel::SingleRay,
            Some(name) => <SensorModel as clap::ValueEnum>::from_str(name, false)
                .map_err(|_| bad(1, "5", format!("header: unknown sensor model {name:?} in {:?}", &head[4])))?,
        };
        let names = header(sensors);
        for (k, name) in names.iter().enumerate() {
            match head.get(k) {
                Some(found) if found.trim() == name => {}
                Some(found) => {
                    return Err(bad(
                        1,
                        &format!("{}", k + 1),
                        format!("header: expected column {name:?}, found {found:?}"),
                    ))
                }
                None => return Err(bad(1, &format!("{}", k + 1), format!("header: missing column {name:?}"))),
            }
        }
        if head.len() > COLUMNS {
            return Err(bad(
                1,
                &format!("{}", COLUMNS + 1),
                format!("header: unexpected extra column {:?}", &head[COLUMNS]),
            ));
        }
        let mut samples = Vec::new();
        for record in records {
            let record = record.map_err(|e| bad(e.position().map_or(0, |p| p.line()), "-", e.to_string()))?;
            let line = record.position().map_or(0, |p| p.line());
            if record.len() != COLUMNS {
                return Err(bad(line, "-", format!("{} fields, expected {COLUMNS}", record.len())));
            }
            let num = |k: usize| -> Result<f64, ToolError> {
                let text = record[k].trim();
                let v: f64 = text.parse().map_err(|_| bad(line, &names[k], format!("{text:?} is not a number")))?;
                if v.is_finite() {
                    Ok(v)
                } else {
                    Err(bad(line, &names[k], format!("{text:?} is not finite")))
                }
            };
            let mut s =
                Sample { time_s: num(0)?, x_m: num(1)?, y_m: num(2)?, heading_rad: num(3)?, ..Default::default() };
            for i in 0..DISTANCE_SENSORS {
                let k = 4 + i;
                let v = num(k)?;
                if !(0.0..=255.0).contains(&v) {
                    return Err(bad(line, &names[k], format!("distance value {v} outside 0…255")));
                }
                s.distances[i] = v as f32;
            }
            for i in 0..CAMERA_BLOCKS {
                let k = 4 + DISTANCE_SENSORS + i;
                let v = num(k)?;
                if v != 0.0 && v != 1.0 {
                    return Err(bad(line, &names[k], format!("camera block {v} is neither 0 nor 1")));
                }
                s.camera[i] = v as f32;
            }
            let k = 4 + DISTANCE_SENSORS + CAMERA_BLOCKS;
            for (i, speed) in [&mut s.left_steps_s, &mut s.right_steps_s].into_iter().enumerate() {
                let v = num(k + i)?;
                if v.abs() > f64::from(MAX_WHEEL_SPEED) {
                    return Err(bad(
                        line,
                        &names[k + i],
                        format!("wheel speed {v} outside ±{MAX_WHEEL_SPEED} steps/s"),
                    ));
                }
                *speed = v as f32;
            }
            s.event = record[k + 2].trim().to_owned();
            samples.push(s);
        }
        Ok(Self { samples, sensors })
    }

    /// Writes the dataset atomically as CSV.
    pub fn write_csv(&self, path: &Path) -> Result<(), ToolError> {
        write_atomically(path, |w| {
            let mut csv = csv::Writer::from_writer(w);
            csv.write_record(header(self.sensors))?;
            let mut row: Vec<String> = Vec::with_capacity(COLUMNS);
            for s in &self.samples {
                row.clear();
                row.push(format!("{}", s.time_s));
                row.push(format!("{}", s.x_m));
                row.push(format!("{}", s.y_m));
                row.push(format!("{}", s.heading_rad));
                row.extend(s.distances.iter().map(|v| format!("{v}")));
                row.extend(s.camera.iter().map(|v| format!("{v}")));
                row.push(format!("{}", s.left_steps_s));
                row.push(format!("{}", s.right_steps_s));
                row.push(s.event.clone());
                csv.write_record(&row)?;
            }
            csv.flush()?;
            Ok(())
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample(k: usize) -> Sample {
        Sample {
            time_s: k as f64 * 0.064,
            x_m: 0.1 * k as f64,
            y_m: -0.25,
            heading_rad: 1.5,
            distances: core::array::from_fn(|i| (i * 30 + k) as f32),
            camera: core::array::from_fn(|i| ((i + k) % 2) as f32),
            left_steps_s: 123.5,
            right_steps_s: -300.0,
            event: if k == 1 { "catch:red;placed:red".into() } else { String::new() },
        }
    }

    #[test]
    fn round_trip_is_exact() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("d.csv");
        let data = Dataset::new((0..5).map(sample).collect());
        data.write_csv(&path).unwrap();
        let text = std::fs::read_to_string(&path).unwrap();
        assert!(text.starts_with("time_s,x_m,y_m,heading_rad,d0,"));
        assert_eq!(Dataset::read_csv(&path).unwrap(), data);
    }

    #[test]
    fn the_distance_columns_name_other_sensors_than_the_papers() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("lobe.csv");
        let data = Dataset { sensors: SensorModel::Lobe, ..Dataset::new((0..3).map(sample).collect()) };
        data.write_csv(&path).unwrap();
        let text = std::fs::read_to_string(&path).unwrap();
        assert!(text.starts_with("time_s,x_m,y_m,heading_rad,d0[lobe],d1[lobe],"), "{text}");
        assert!(text.lines().next().unwrap().contains("d7[lobe],c0,"));
        assert_eq!(Dataset::read_csv(&path).unwrap(), data);
        let e = error_of(&text.replace("d3[lobe]", "d3"));
        assert!(e.contains("line 1, column 8") && e.contains("expected column \"d3[lobe]\""), "{e}");
        let e = error_of(&text.replace("[lobe]", "[sonar]"));
        assert!(e.contains("line 1, column 5") && e.contains("unknown sensor model \"sonar\""), "{e}");
    }

    fn error_of(text: &str) -> String {
        Dataset::from_reader(text.as_bytes(), Path::new("x.csv")).unwrap_err().to_string()
    }

    #[test]
    fn errors_name_line_and_column() {
        let head = header(SensorModel::SingleRay).join(",");
        let good = "0,0,0,0,1,2,3,4,5,6,7,8,0,0,0,0,0,0,0,1,10,20,";
        assert_eq!(Dataset::from_reader(format!("{head}\n{good}\n").as_bytes(), Path::new("x")).unwrap().len(), 1);
        let e = error_of(&format!("{head}\n{good}\n{}\n", good.replace("1,2,3", "1,abc,3")));
        assert!(e.contains("line 3, column d1") && e.contains("not a number"), "{e}");
        let e = error_of(&format!("{head}\n{}\n", good.replace("0,1,10", "0,7,10")));
        assert!(e.contains("line 2, column c7"), "{e}");
        let e = error_of(&format!("{head}\n{}\n", good.replace("1,2,3", "1,256,3")));
        assert!(e.contains("column d1") && e.contains("outside"), "{e}");
        let e = error_of(&format!("{head}\n0,0,0\n"));
        assert!(e.contains("line 2") && e.contains("3 fields"), "{e}");
        let e = error_of(&head.replace("d3", "dist3"));
        assert!(e.contains("line 1, column 8") && e.contains("\"d3\""), "{e}");
        assert!(error_of("").contains("empty file"));
        let e = error_of(&format!("{head}\n{}\n", good.replace("10,20", "NaN,20")));
        assert!(e.contains("column left_steps_s") && e.contains("not finite"), "{e}");
        let e = error_of(&format!("{head}\n{good}\n{}\n", good.replace("10,20", "1e30,20")));
        assert!(e.contains("line 3, column left_steps_s") && e.contains("outside ±300"), "{e}");
        let e = error_of(&format!("{head}\n{}\n", good.replace("10,20", "10,-300.5")));
        assert!(e.contains("line 2, column right_steps_s") && e.contains("outside ±300"), "{e}");
        let edge = good.replace("10,20", "300,-300");
        assert_eq!(Dataset::from_reader(format!("{head}\n{edge}\n").as_bytes(), Path::new("x")).unwrap().len(), 1);
    }
}

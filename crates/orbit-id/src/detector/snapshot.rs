//! Serialisation of a [`Detector`]: the format number, the settings and the state. Everything
//! else (FFT plan, taper, work buffers, the bore geometry) is rebuilt from them on restore by
//! [`Detector::from_parts`].

use core::fmt;

use serde::de::{self, Deserializer, IgnoredAny, MapAccess, SeqAccess, Visitor};
use serde::{Deserialize, Serialize};

use super::{Detector, State};
use crate::settings::Settings;

/// Serialisation format version of [`Detector`].
pub const SNAPSHOT_FORMAT: u32 = 5;

#[derive(Serialize)]
struct SnapshotRef<'a> {
    format: u32,
    settings: &'a Settings,
    state: &'a State,
}

impl Serialize for Detector {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        SnapshotRef {
            format: SNAPSHOT_FORMAT,
            settings: &self.settings,
            state: &self.state,
        }
        .serialize(serializer)
    }
}

const FIELDS: &[&str] = &["format", "settings", "state"];

/// The format is read and checked before anything else: a snapshot of another format is
/// refused by its number, whatever layout follows it.
impl<'de> Deserialize<'de> for Detector {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        deserializer.deserialize_struct("Snapshot", FIELDS, SnapshotVisitor)
    }
}

fn supported<E: de::Error>(format: u32) -> Result<(), E> {
    if format == SNAPSHOT_FORMAT {
        Ok(())
    } else {
        Err(E::custom(format!(
            "detector snapshot format {format} is not supported, expected {SNAPSHOT_FORMAT}"
        )))
    }
}

#[derive(Deserialize)]
#[serde(field_identifier, rename_all = "lowercase")]
enum Field {
    Format,
    Settings,
    State,
    #[serde(other)]
    Other,
}

struct SnapshotVisitor;

impl<'de> Visitor<'de> for SnapshotVisitor {
    type Value = Detector;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("a detector snapshot: format, settings and state")
    }

    /// Binary formats (postcard): the fields in order.
    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Detector, A::Error> {
        let format: u32 = seq
            .next_element()?
            .ok_or_else(|| de::Error::invalid_length(0, &self))?;
        supported(format)?;
        let settings = seq
            .next_element()?
            .ok_or_else(|| de::Error::invalid_length(1, &self))?;
        let state = seq
            .next_element()?
            .ok_or_else(|| de::Error::invalid_length(2, &self))?;
        Detector::from_parts(settings, state).map_err(de::Error::custom)
    }

    /// Self-describing formats (JSON): the format is checked as soon as it is read, which is
    /// first in every snapshot the detector writes.
    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Detector, A::Error> {
        let mut format = None;
        let mut settings = None;
        let mut state = None;
        while let Some(key) = map.next_key()? {
            match key {
                Field::Format => {
                    if format.is_some() {
                        return Err(de::Error::duplicate_field("format"));
                    }
                    let f: u32 = map.next_value()?;
                    supported(f)?;
                    format = Some(f);
                }
                Field::Settings => {
                    if settings.is_some() {
                        return Err(de::Error::duplicate_field("settings"));
                    }
                    settings = Some(map.next_value()?);
                }
                Field::State => {
                    if state.is_some() {
                        return Err(de::Error::duplicate_field("state"));
                    }
                    state = Some(map.next_value()?);
                }
                Field::Other => {
                    map.next_value::<IgnoredAny>()?;
                }
            }
        }
        format.ok_or_else(|| de::Error::missing_field("format"))?;
        let settings = settings.ok_or_else(|| de::Error::missing_field("settings"))?;
        let state = state.ok_or_else(|| de::Error::missing_field("state"))?;
        Detector::from_parts(settings, state).map_err(de::Error::custom)
    }
}

#[cfg(test)]
mod tests;

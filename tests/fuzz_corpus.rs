//! Replays the fuzzer's corpus (fuzz/corpus/scenario) and a few hostile inputs, so that a
//! regression found once fails CI for good, and checks each refusal against the entry itself:
//!
//! - an entry that is not JSON is refused as such (serde_json, the reference reader, rejects
//!   it too, or it is over the size limit), and JSON is never refused as "not JSON";
//! - JSON that is not an object is refused naming `scenario`, the whole;
//! - a refusal of JSON names a field path that is in the entry (an unknown field: a key the
//!   entry has; a bad value: the value at that path), or a field the entry leaves at its
//!   default that a bound involving the entry's own fields names;
//! - the named field carries the fault: with that key removed from the entry, the same
//!   refusal no longer comes.

#![cfg(not(target_arch = "wasm32"))]

use diffusion_guidance::Error;
use serde_json::Value;

#[path = "common/untrusted.rs"]
mod untrusted;

/// One step of a field path: an object key or a list index.
#[derive(Debug, Clone, PartialEq)]
enum Step {
    Key(String),
    Index(usize),
}

/// `actuators[1].start[0]` → Key(actuators), Index(1), Key(start), Index(0).
fn steps(path: &str) -> Vec<Step> {
    let mut out = Vec::new();
    for part in path.split('.') {
        let (name, mut rest) = part.split_at(part.find('[').unwrap_or(part.len()));
        out.push(Step::Key(name.to_string()));
        while let Some(r) = rest.strip_prefix('[') {
            let end = r.find(']').expect("a closed index");
            out.push(Step::Index(r[..end].parse().expect("a numeric index")));
            rest = &r[end + 1..];
        }
    }
    out
}

/// [`steps`] for a path that may not be one (`None` then).
fn steps_checked(path: &str) -> Option<Vec<Step>> {
    let ok = path.split('.').all(|part| {
        let (name, rest) = part.split_at(part.find('[').unwrap_or(part.len()));
        !name.contains(']')
            && rest.split_inclusive(']').all(|r| {
                r.strip_prefix('[')
                    .and_then(|r| r.strip_suffix(']'))
                    .is_some_and(|i| i.parse::<usize>().is_ok())
            })
    });
    ok.then(|| steps(path))
}

/// The value at `path` in `v`, if every step resolves.
fn at<'a>(v: &'a Value, path: &[Step]) -> Option<&'a Value> {
    path.iter().try_fold(v, |v, s| match s {
        Step::Key(k) => v.get(k),
        Step::Index(i) => v.get(i),
    })
}

/// `v` without the last key of `path` that resolves (its parent object loses that key).
fn without(v: &Value, path: &[Step]) -> Option<Value> {
    let last_key = (0..path.len())
        .rev()
        .find(|&i| matches!(path[i], Step::Key(_)) && at(v, &path[..=i]).is_some())?;
    let mut out = v.clone();
    let parent = path[..last_key].iter().try_fold(&mut out, |v, s| match s {
        Step::Key(k) => v.get_mut(k),
        Step::Index(i) => v.get_mut(i),
    })?;
    let Step::Key(k) = &path[last_key] else {
        unreachable!()
    };
    parent.as_object_mut()?.remove(k);
    Some(out)
}

#[derive(Default, Debug)]
struct Tally {
    not_utf8: usize,
    not_json: usize,
    not_object: usize,
    valid: usize,
    unknown_field: usize,
    bad_value: usize,
    defaulted_bound: usize,
}

/// Checks one entry's refusal against the entry (module documentation).
fn check_refusal(name: &str, text: &str, tally: &mut Tally) {
    let e = match diffusion_guidance::validate(text) {
        Ok(_) => {
            tally.valid += 1;
            return;
        }
        Err(e) => e,
    };
    let doc = serde_json::from_str::<Value>(text);
    let (field, unknown) = match &e {
        Error::Json { .. } => {
            assert!(
                doc.is_err()
                    || text.len() > diffusion_guidance::format::scenario::MAX_SCENARIO_BYTES,
                "{name}: refused as not JSON, but it is: {e}"
            );
            tally.not_json += 1;
            return;
        }
        Error::InvalidField { field, .. } => (field, false),
        Error::UnknownField { field, .. } => (field, true),
        other => panic!("{name}: validation failed with {other:?}"),
    };
    let doc = doc.unwrap_or_else(|j| panic!("{name}: not JSON ({j}) but refused as {e}"));
    if !doc.is_object() {
        // JSON that is no object at all: the refusal names the scenario itself.
        assert_eq!(field, "scenario", "{name}: {e}");
        tally.not_object += 1;
        return;
    }
    if unknown {
        // The unknown key may hold any characters (even `.` or `[`) and is quoted to 40 of
        // them: find the object of the entry that has it, then remove it.
        let found = (0..=field.len())
            .filter(|&i| field.is_char_boundary(i))
            .find_map(|i| {
                let (parent, key) = if i == 0 {
                    (doc.as_object()?, field.as_str())
                } else {
                    let head = field[..i].strip_suffix('.')?;
                    (at(&doc, &steps_checked(head)?)?.as_object()?, &field[i..])
                };
                let k = parent
                    .keys()
                    .find(|k| k.chars().take(40).collect::<String>() == key)?;
                Some((field[..i].to_string(), k.clone()))
            });
        let (parent, key) =
            found.unwrap_or_else(|| panic!("{name}: unknown field {field} is not in the entry"));
        let mut repaired = doc.clone();
        let obj = if parent.is_empty() {
            repaired.as_object_mut()
        } else {
            steps(parent.strip_suffix('.').unwrap())
                .iter()
                .try_fold(&mut repaired, |v, s| match s {
                    Step::Key(k) => v.get_mut(k),
                    Step::Index(i) => v.get_mut(i),
                })
                .and_then(Value::as_object_mut)
        };
        obj.unwrap().remove(&key);
        if let Err(again) = diffusion_guidance::validate_value(&repaired) {
            assert_ne!(
                again.to_string(),
                e.to_string(),
                "{name}: the same refusal without {key:?}"
            );
        }
        tally.unknown_field += 1;
        return;
    }
    let path = steps(field);
    match at(&doc, &path) {
        Some(_) => tally.bad_value += 1,
        None => {
            // Only a bound over several fields may name a field the entry does not have (one
            // left at its default, e.g. `modes: the Riccati sweep would need …`), or a
            // required part that is missing; never an unknown field.
            assert!(
                !unknown,
                "{name}: unknown field {field} is not in the entry"
            );
            let Error::InvalidField { problem, .. } = &e else {
                unreachable!()
            };
            assert!(
                problem.contains("would need")
                    || problem.contains("missing")
                    || problem.contains("with dimension")
                    || problem.contains("× horizon"),
                "{name}: {field} is not in the entry, and {e} is no bound: {text}"
            );
            tally.defaulted_bound += 1;
            return;
        }
    }
    // The named field carries the fault: without it, this refusal goes.
    let repaired = without(&doc, &path).expect("a key of the path resolves");
    if let Err(again) = diffusion_guidance::validate_value(&repaired) {
        assert_ne!(
            again.to_string(),
            e.to_string(),
            "{name}: the same refusal without {field}: {text}"
        );
    }
}

#[test]
fn fuzz_corpus_replays_without_panics_and_each_refusal_names_its_field() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("fuzz/corpus/scenario");
    let mut tally = Tally::default();
    let mut n = 0;
    for entry in std::fs::read_dir(&dir).expect("the corpus is committed") {
        let path = entry.unwrap().path();
        let bytes = std::fs::read(&path).unwrap();
        untrusted::check(&bytes);
        let name = path.file_name().unwrap().to_string_lossy().into_owned();
        match std::str::from_utf8(&bytes) {
            Ok(text) => check_refusal(&name, text, &mut tally),
            Err(_) => tally.not_utf8 += 1,
        }
        n += 1;
    }
    println!("{n} corpus entries: {tally:?}");
    assert!(n >= 10, "only {n} corpus entries in {}", dir.display());
    // The corpus reaches every kind of check above.
    assert!(
        tally.not_json > 0 && tally.valid > 0 && tally.unknown_field > 0 && tally.bad_value > 0,
        "{tally:?}"
    );
}

#[test]
fn hostile_inputs_are_errors_not_panics() {
    let deep = "[".repeat(10_000);
    // What each must give: not JSON, a refusal naming the field, or (a positive horizon,
    // however small, is in its range (0, 100]) a valid scenario.
    const JSON: Option<&str> = Some("not JSON");
    let cases: [(&[u8], Option<&str>); 9] = [
        (b"\xff\xfe", JSON),
        (b"", JSON),
        (b"null", Some("scenario")),
        (b"{\"modes\": 1e400}", JSON),
        (b"{\"modes\": -0}", Some("modes")),
        (b"{\"actuators\": [{\"start\": NaN}]}", JSON),
        (b"{\"horizon\": 1e-320}", None),
        (b"{\"intervals\": 18446744073709551616}", Some("intervals")),
        (deep.as_bytes(), JSON),
    ];
    for (c, want) in cases {
        untrusted::check(c);
        let Ok(text) = std::str::from_utf8(c) else {
            assert_eq!(want, JSON);
            continue;
        };
        match (want, diffusion_guidance::validate(text)) {
            (None, Ok(_)) | (JSON, Err(Error::Json { .. })) => {}
            (Some(f), Err(Error::InvalidField { field, .. })) if field == f => {}
            (_, got) => panic!("{text:.40}: {got:?}, expected {want:?}"),
        }
    }
}

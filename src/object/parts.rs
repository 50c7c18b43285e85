//! Part requests: `--part`, `--avoid` and the offline prompt mapping of `--prompt`.
//!
//! ## Prompt mapping
//! 1. Lower-case, split into words (letters only).
//! 2. Part mentions: a word (or two-word phrase) that is a part name of the object, or a
//!    synonym from [`SYNONYMS`] whose canonical name is a part of the object.
//! 3. A mention within three words after a negation (`not`, `avoid`, `without`, `never`,
//!    `except`, `away`, `don't`) is avoided; any other mention is a target.
//! 4. With no target mention, the intent decides: *use* words (`use`, `using`, `operate`,
//!    `cut`, `hammer`, `pour`, `drink`, `spray`, `drill`, `screw`) target the grip part
//!    (the first of `handle`, `grip`, `body` that the object has); *hand-over* words
//!    (`hand`+`me`/`over`, `give`, `pass`, `handover`) avoid the grip part so the receiver
//!    can take it; anything else (`grasp`, `pick`, `hold`, `lift`, …) takes the whole object.
//! 5. Errors: two different target parts (ambiguous), a part that is both target and avoided,
//!    a part word the object does not have (lists the known parts), both a use and a
//!    hand-over intent without a part, or every part avoided.
use super::Object;
use crate::error::{Error, Result};
use serde::{Deserialize, Serialize};

/// Synonym → canonical part name.
pub const SYNONYMS: &[(&str, &str)] = &[
    ("grip", "handle"),
    ("handgrip", "handle"),
    ("haft", "handle"),
    ("helve", "handle"),
    ("hilt", "handle"),
    ("knob", "handle"),
    ("edge", "blade"),
    ("cutting", "blade"),
    ("lid", "cap"),
    ("top", "cap"),
    ("neck", "cap"),
    ("cup", "body"),
    ("barrel", "body"),
    ("container", "body"),
    ("bowl", "body"),
    ("pot", "body"),
    ("tube", "body"),
    ("striking", "head"),
    ("lamp", "head"),
    ("bit", "shaft"),
    ("tip", "shaft"),
    ("nozzle", "head"),
    ("sprayer", "head"),
    ("trigger", "head"),
];

const NEGATIONS: &[&str] = &[
    "not", "avoid", "avoiding", "without", "never", "except", "away", "dont", "don",
];
const USE: &[&str] = &[
    "use", "using", "operate", "cut", "hammer", "pour", "drink", "spray", "drill", "screw", "stir",
];
const HANDOVER: &[&str] = &["give", "pass", "handover", "hand-over"];

/// Resolved request: which parts contacts should lie on, which they must avoid.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct PartRequest {
    /// Target part names (empty = whole object).
    pub target: Vec<String>,
    /// Avoided part names.
    pub avoid: Vec<String>,
    /// The prompt it came from, if any.
    pub prompt: Option<String>,
    /// How the prompt was read (for the output record).
    pub reading: Option<String>,
}

impl PartRequest {
    /// Target mask over the object's parts (all true for the whole object minus avoided).
    pub fn target_mask(&self, obj: &Object) -> Vec<bool> {
        obj.parts
            .iter()
            .map(|p| {
                if self.target.is_empty() {
                    !self.avoid.contains(p)
                } else {
                    self.target.contains(p)
                }
            })
            .collect()
    }
    /// Avoided mask.
    pub fn avoid_mask(&self, obj: &Object) -> Vec<bool> {
        obj.parts.iter().map(|p| self.avoid.contains(p)).collect()
    }
    /// True when the request restricts contacts (some part is not a target).
    pub fn is_partial(&self, obj: &Object) -> bool {
        self.target_mask(obj).iter().any(|t| !t)
    }
}

fn canonical(word: &str) -> &str {
    SYNONYMS
        .iter()
        .find(|(s, _)| *s == word)
        .map(|(_, c)| *c)
        .unwrap_or(word)
}

/// Build a request from explicit `--part` / `--avoid` names and an optional `--prompt`.
pub fn resolve(obj: &Object, part: &[String], avoid: &[String], prompt: Option<&str>) -> Result<PartRequest> {
    for p in part.iter().chain(avoid) {
        obj.part_index(p)?;
    }
    let mut req = PartRequest {
        target: part.to_vec(),
        avoid: avoid.to_vec(),
        prompt: prompt.map(|s| s.to_string()),
        reading: None,
    };
    if let Some(pr) = prompt {
        let (t, a, reading) = read_prompt(obj, pr)?;
        for x in t {
            if !req.target.contains(&x) {
                req.target.push(x);
            }
        }
        for x in a {
            if !req.avoid.contains(&x) {
                req.avoid.push(x);
            }
        }
        req.reading = Some(reading);
    }
    if let Some(both) = req.target.iter().find(|t| req.avoid.contains(t)) {
        return Err(Error::Prompt {
            prompt: prompt.unwrap_or("").into(),
            why: format!("part '{both}' is both requested and avoided"),
        });
    }
    if req.target.is_empty() && !req.avoid.is_empty() && obj.parts.iter().all(|p| req.avoid.contains(p)) {
        return Err(Error::Config(
            "every part of the object is avoided; nothing is left to grasp".into(),
        ));
    }
    Ok(req)
}

fn read_prompt(obj: &Object, prompt: &str) -> Result<(Vec<String>, Vec<String>, String)> {
    let err = |why: String| Error::Prompt {
        prompt: prompt.into(),
        why,
    };
    let lower = prompt
        .to_lowercase()
        .replace("hand over", "handover")
        .replace("hand me", "handover me");
    let words: Vec<String> = lower
        .split(|c: char| !c.is_alphabetic() && c != '-')
        .filter(|w| !w.is_empty())
        .map(|w| w.trim_matches('-').to_string())
        .collect();
    if words.is_empty() {
        return Err(err("the prompt has no words".into()));
    }
    let mut targets: Vec<String> = Vec::new();
    let mut avoids: Vec<String> = Vec::new();
    let mut last_neg: Option<usize> = None;
    let known_part_words: Vec<&str> = SYNONYMS
        .iter()
        .flat_map(|(s, c)| [*s, *c])
        .chain([
            "handle", "blade", "body", "head", "cap", "shaft", "spout", "rim", "base",
        ])
        .collect();
    let obj_name_words: Vec<String> = obj
        .name
        .to_lowercase()
        .split(|c: char| !c.is_alphabetic())
        .map(String::from)
        .collect();
    for (i, w) in words.iter().enumerate() {
        if NEGATIONS.contains(&w.as_str()) {
            last_neg = Some(i);
            continue;
        }
        let c = canonical(w);
        let hit = obj.parts.iter().find(|p| p.as_str() == w || p.as_str() == c).cloned();
        let negated = last_neg.is_some_and(|n| i - n <= 3);
        match hit {
            Some(p) => {
                let list = if negated { &mut avoids } else { &mut targets };
                if !list.contains(&p) {
                    list.push(p);
                }
            }
            None => {
                // a part word this object lacks (but not the object's own name, e.g. "the bowl")
                let is_part_word = ["handle", "blade", "head", "cap", "shaft", "spout"].contains(&c);
                if is_part_word && known_part_words.contains(&w.as_str()) && !obj_name_words.contains(w) {
                    return Err(err(format!(
                        "this object has no part '{w}'; its parts are: {}",
                        obj.parts.join(", ")
                    )));
                }
            }
        }
    }
    if targets.len() > 1 {
        return Err(err(format!(
            "it names several parts to grasp ({}); name one, or say which to avoid",
            targets.join(", ")
        )));
    }
    let has = |l: &[&str]| words.iter().any(|w| l.contains(&w.as_str()));
    let is_use = has(USE);
    // "hand it over", "hand me …"
    let hand_phrase = words.iter().enumerate().any(|(i, w)| {
        w == "hand"
            && words[i + 1..(i + 3).min(words.len())]
                .iter()
                .any(|x| x == "me" || x == "over")
    });
    let is_handover = has(HANDOVER) || hand_phrase;
    let grip = ["handle", "grip", "body"]
        .iter()
        .find(|g| obj.parts.iter().any(|p| p == *g))
        .map(|s| s.to_string());
    let reading;
    if targets.is_empty() {
        if is_use && is_handover {
            return Err(err("it asks both to use the object and to hand it over".into()));
        }
        if is_use {
            match &grip {
                Some(g) if obj.parts.len() > 1 => {
                    targets.push(g.clone());
                    reading = format!("intent 'use': grasp the {g}");
                }
                _ => reading = "intent 'use': the object has no separate grip part; whole object".into(),
            }
        } else if is_handover {
            match &grip {
                Some(g) if obj.parts.len() > 1 && g == "handle" => {
                    if !avoids.contains(g) {
                        avoids.push(g.clone());
                    }
                    reading = "intent 'hand-over': leave the handle free for the receiver".into();
                }
                _ => reading = "intent 'hand-over': no handle to leave free; whole object".into(),
            }
        } else {
            reading = "no part named: whole object".into();
        }
    } else {
        reading = format!("grasp the {}", targets[0]);
    }
    let reading = if avoids.is_empty() {
        reading
    } else {
        format!("{reading}; avoid {}", avoids.join(", "))
    };
    Ok((targets, avoids, reading))
}

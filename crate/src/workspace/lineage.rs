//! Lineage and names: where an entry came from (the loaded root of its chain of copies and
//! levels, what level it is), the names the core gives (numbered when taken, levels named from
//! lineage) and the download names. Nothing here parses a name back into data.

use super::scene::{EntryState, LevelInfo, Origin};
use super::{MeshId, Workspace};
use crate::error::{Error, Result};
use crate::simplify::SimplifyMethod;

impl Workspace {
    /// `wanted`, or "wanted (2)", "wanted (3)"…: the first no other live or deleted entry holds.
    pub(super) fn unique_name(&self, wanted: &str, except: Option<MeshId>) -> String {
        let taken = |n: &str| {
            self.entries.iter().any(|(id, e)| Some(*id) != except && e.state != EntryState::Retained && e.name == n)
        };
        if !taken(wanted) {
            return wanted.to_string();
        }
        let base = strip_number(wanted);
        (2..).map(|k| format!("{base} ({k})")).find(|n| !taken(n)).expect("a free number")
    }

    /// The loaded entry a chain of copies and levels started from (kept while anything descends
    /// from it, so this is always the true root).
    pub fn original_of(&self, id: MeshId) -> Result<MeshId> {
        let mut current = id;
        // Sources have smaller ids, so this ends; the bound guards against a broken entry.
        for _ in 0..=self.entries.len() {
            match self.any(current)?.origin.source() {
                None => return Ok(current),
                Some(s) => current = s,
            }
        }
        Err(Error::Internal(format!("entry {id} has a lineage cycle")))
    }

    /// Method and classic passes of a level (or of a copy of one), from lineage.
    pub fn level_info(&self, id: MeshId) -> Result<Option<LevelInfo>> {
        let Some((method, _)) = self.level_step(id)? else { return Ok(None) };
        let mut passes = 0;
        let mut current = Some(id);
        while let Some(c) = current {
            if let Some((SimplifyMethod::Classic, p)) = self.any(c)?.level {
                passes += p;
            }
            current = self.any(c)?.origin.source();
        }
        let triangles = self.any(id)?.stats().triangles;
        let original_triangles = self.any(self.original_of(id)?)?.stats().triangles;
        let percent_of_original =
            if original_triangles > 0 { 100.0 * triangles as f64 / original_triangles as f64 } else { 0.0 };
        Ok(Some(LevelInfo { method, passes, triangles, original_triangles, percent_of_original }))
    }

    /// The simplification step that made this entry's mesh: its own, or (a copy) its source's.
    fn level_step(&self, id: MeshId) -> Result<Option<super::LevelStep>> {
        let mut current = id;
        loop {
            let e = self.any(current)?;
            match (&e.origin, e.level) {
                (_, Some(step)) => return Ok(Some(step)),
                (Origin::CopyOf { source }, None) => current = *source,
                _ => return Ok(None),
            }
        }
    }

    /// The name a level of `source` gets: "spot.obj · qem 10%", from the nearest entry of the
    /// chain that is not a level (a loaded model or a copy of one).
    pub(super) fn level_name(&self, source: MeshId, method: SimplifyMethod, triangles: usize) -> Result<String> {
        let mut base = source;
        while self.level_step(base)?.is_some() {
            base = self.any(base)?.origin.source().ok_or_else(|| Error::Internal("a level without a source".into()))?;
        }
        let original = self.any(self.original_of(source)?)?.stats().triangles;
        let pct = if original > 0 { 100.0 * triangles as f64 / original as f64 } else { 0.0 };
        let pct = if pct >= 10.0 || pct == 0.0 { format!("{pct:.0}%") } else { format!("{pct:.2}%") };
        let method = match method {
            SimplifyMethod::Qem => "qem",
            SimplifyMethod::Classic => "classic",
        };
        Ok(format!("{} · {method} {pct}", self.any(base)?.name))
    }

    /// "cow.obj" for a loaded model and its copies; "cow-qem-10pct.obj" for a qem level,
    /// "cow-classic-5.obj" for five classic passes (from the root's file name).
    pub(super) fn file_name(&self, id: MeshId) -> Result<String> {
        let Origin::Loaded { file } = &self.any(self.original_of(id)?)?.origin else {
            return Err(Error::Internal("a lineage root that was not loaded".into()));
        };
        let stem = file.rsplit_once('.').map_or(file.as_str(), |(s, _)| s);
        let stem: String =
            stem.chars().map(|c| if c.is_alphanumeric() || "-_.".contains(c) { c } else { '_' }).collect();
        let stem = if stem.is_empty() { "model".to_string() } else { stem };
        Ok(match self.level_info(id)? {
            None => format!("{stem}.obj"),
            Some(l) if l.method == SimplifyMethod::Classic && l.passes > 0 => {
                format!("{stem}-classic-{}.obj", l.passes)
            }
            Some(l) => {
                let p = l.percent_of_original;
                let p = if p >= 10.0 || p == 0.0 { format!("{p:.0}") } else { format!("{p:.2}") };
                let p = if p.contains('.') { p.trim_end_matches('0').trim_end_matches('.').to_string() } else { p };
                let method = if l.method == SimplifyMethod::Qem { "qem" } else { "classic" };
                format!("{stem}-{method}-{p}pct.obj")
            }
        })
    }
}

/// "spot.obj (3)" → "spot.obj": the base a new number goes on.
fn strip_number(name: &str) -> &str {
    if let Some(open) = name.strip_suffix(')').and_then(|n| n.rfind(" (").map(|i| (i, n))) {
        let (i, n) = open;
        if n[i + 2..].chars().all(|c| c.is_ascii_digit()) && i + 2 < n.len() {
            return &n[..i];
        }
    }
    name
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::progress::Progress;
    use crate::simplify::{SimplifyOptions, Target};
    use crate::workspace::{CopyOptions, ScenePatch};

    use crate::testing::balls as ws_with;

    fn name(ws: &Workspace, id: MeshId) -> String {
        ws.info(id).unwrap().name
    }

    fn qem(ratio: f64) -> SimplifyOptions {
        SimplifyOptions { target: Target::ratio(ratio), ..SimplifyOptions::default() }
    }

    #[test]
    fn names_are_numbered_among_live_and_deleted_entries() {
        let (mut ws, ids) = ws_with(&["spot.obj", "spot.obj", "spot.obj"]);
        assert_eq!(ids.iter().map(|&i| name(&ws, i)).collect::<Vec<_>>(), ["spot.obj", "spot.obj (2)", "spot.obj (3)"]);
        // A deleted entry keeps its name taken (it can come back); a purged one frees it.
        ws.delete(ids[1]).unwrap();
        let d = ws.copy(ids[0], &CopyOptions::default()).unwrap();
        assert_eq!(name(&ws, d), "spot.obj (4)");
        ws.purge(ids[1]);
        let e = ws.copy(ids[0], &CopyOptions::default()).unwrap();
        assert_eq!(name(&ws, e), "spot.obj (2)");
        // A rename to a taken name is numbered; to its own name, unchanged; to nothing, refused.
        let r = ws.update(ids[2], &ScenePatch { name: Some("  spot.obj ".into()), ..ScenePatch::default() }).unwrap();
        assert_eq!(r.name, "spot.obj (3)", "its own number is free to it");
        let same = ws.update(ids[0], &ScenePatch { name: Some("spot.obj".into()), ..ScenePatch::default() }).unwrap();
        assert_eq!(same.name, "spot.obj");
        let blank = ScenePatch { name: Some(" ".into()), ..ScenePatch::default() };
        assert!(matches!(ws.update(ids[0], &blank), Err(Error::InvalidArgument(_))));
        assert_eq!(strip_number("a (2) (12)"), "a (2)");
        assert_eq!(strip_number("a ()"), "a ()");
    }

    #[test]
    fn lineage_survives_the_original() {
        let (mut ws, ids) = ws_with(&["cow.obj"]);
        let a = ids[0];
        let (l1, _) = ws.simplify(a, &qem(0.5), &mut Progress::none()).unwrap();
        let c = ws.copy(l1, &CopyOptions::default()).unwrap();
        let (l2, r2) = ws.simplify(c, &qem(0.5), &mut Progress::none()).unwrap();
        for id in [l1, c, l2] {
            assert_eq!(ws.info(id).unwrap().original, a);
        }
        let before = ws.info(l2).unwrap().level.unwrap();
        assert_eq!(before.original_triangles, 528);
        assert_eq!(before.triangles, r2.triangles_out);
        // The smell: after the original went, "% of original" had no original. It is retained.
        ws.delete(a).unwrap();
        ws.purge(a);
        assert_eq!(ws.original_of(l2).unwrap(), a, "the root is kept while its levels live");
        assert_eq!(ws.info(l2).unwrap().level.unwrap(), before);
        assert!(ws.scene().models.iter().all(|m| m.id != a));
        assert_eq!(ws.restore(a).map(|_| ()), Err(Error::UnknownMesh(a)), "retained is not restorable");
        // Once nothing descends from it, it goes for good.
        for id in [l1, c, l2] {
            ws.purge(id);
        }
        assert!(ws.entries.is_empty());
    }

    #[test]
    fn levels_are_named_and_downloaded_from_lineage() {
        let (mut ws, ids) = ws_with(&["rocker arm.obj"]);
        let a = ids[0];
        let o = SimplifyOptions { method: SimplifyMethod::Classic, passes: Some(1), ..SimplifyOptions::default() };
        let (l1, _) = ws.simplify(a, &o, &mut Progress::none()).unwrap();
        let i1 = ws.info(l1).unwrap();
        let l = i1.level.unwrap();
        assert_eq!((l.method, l.passes), (SimplifyMethod::Classic, 1));
        assert!(i1.name.starts_with("rocker arm.obj · classic "), "{}", i1.name);
        assert_eq!(i1.file_name, "rocker_arm-classic-1.obj");
        // A pass from the level: two passes from the original. A rename changes no file name.
        ws.update(a, &ScenePatch { name: Some("Bob".into()), ..ScenePatch::default() }).unwrap();
        let (l2, _) = ws.simplify(l1, &o, &mut Progress::none()).unwrap();
        let i2 = ws.info(l2).unwrap();
        assert_eq!(i2.level.unwrap().passes, 2);
        assert_eq!(i2.file_name, "rocker_arm-classic-2.obj");
        assert!(i2.name.starts_with("Bob · classic "), "named from the nearest non-level: {}", i2.name);
        // qem: the share of the original, in the name and the file name.
        let (q, _) = ws.simplify(a, &qem(0.5), &mut Progress::none()).unwrap();
        let iq = ws.info(q).unwrap();
        assert_eq!(iq.level.unwrap().passes, 0);
        assert_eq!(iq.level.unwrap().percent_of_original, 50.0);
        assert_eq!((iq.name.as_str(), iq.file_name.as_str()), ("Bob · qem 50%", "rocker_arm-qem-50pct.obj"));
        // A copy of a level is that level too.
        let c = ws.copy(q, &CopyOptions::default()).unwrap();
        assert_eq!(ws.info(c).unwrap().level, iq.level);
        assert_eq!(ws.info(c).unwrap().file_name, iq.file_name);
        assert_eq!(ws.info(a).unwrap().file_name, "rocker_arm.obj");
        assert_eq!(ws.info(a).unwrap().level, None);
    }
}

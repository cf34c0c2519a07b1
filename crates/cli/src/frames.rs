//! `--frames` and the output name of a frame sequence: a range of frame numbers
//! (`7`, `1-48`, `1-48x2`) and a name whose run of `#` becomes the zero-padded frame
//! number, as Blender's output path (`shot_####.exr`, frame 7 → `shot_0007.exr`).

use std::path::{Path, PathBuf};

/// The frames of `--frames`: first..=last every `step` (first ≤ last, step ≥ 1).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct FrameRange {
    /// The first frame.
    pub first: u32,
    /// The last frame asked for (the last rendered is the last of the steps ≤ it).
    pub last: u32,
    /// The step between frames.
    pub step: u32,
}

impl FrameRange {
    /// The frame numbers, in order.
    pub fn iter(&self) -> impl Iterator<Item = u32> {
        (self.first..=self.last).step_by(self.step as usize)
    }

    /// How many frames the range holds.
    pub fn len(&self) -> u64 {
        u64::from((self.last - self.first) / self.step) + 1
    }

    /// One frame only.
    pub fn is_single(&self) -> bool {
        self.len() == 1
    }
}

/// The most frames one command renders: 1,000,000 (over 11 hours at 24 fps), so a typo
/// such as `1-4000000000` is refused instead of listing billions of names.
pub const MAX_FRAMES: u64 = 1_000_000;

/// `--frames`: `N`, `A-B` (A ≤ B) or `A-BxS` (S ≥ 1), frame numbers in 0..=u32::MAX, at
/// most [`MAX_FRAMES`] of them.
pub fn parse_frames(s: &str) -> Result<FrameRange, String> {
    let err = || {
        format!("--frames `{s}`: expected a frame N, a range A-B with A <= B, or A-BxS stepping by S >= 1 (e.g. 7, 1-48, 1-48x2)")
    };
    let num = |t: &str| -> Result<u32, String> {
        if t.is_empty() || !t.bytes().all(|b| b.is_ascii_digit()) {
            return Err(err());
        }
        t.parse::<u32>().map_err(|_| err())
    };
    let t = s.trim();
    let (range, step) = match t.split_once(['x', 'X']) {
        Some((r, st)) => (r, num(st)?),
        None => (t, 1),
    };
    let (first, last) = match range.split_once('-') {
        Some((a, b)) => (num(a)?, num(b)?),
        None if step == 1 && !t.contains(['x', 'X']) => {
            let n = num(range)?;
            (n, n)
        }
        None => return Err(err()),
    };
    if first > last || step == 0 {
        return Err(err());
    }
    let range = FrameRange { first, last, step };
    if range.len() > MAX_FRAMES {
        return Err(format!(
            "--frames `{s}` is {} frames: at most {MAX_FRAMES} in one command",
            range.len()
        ));
    }
    Ok(range)
}

/// An output name with the frame number's place: the file name split around its one
/// run of `#` (`width` of them).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct FramePattern {
    folder: PathBuf,
    before: String,
    width: usize,
    after: String,
}

impl FramePattern {
    /// The pattern of `path`: `None` when its file name has no `#`.
    ///
    /// # Errors
    /// A message naming the path when a `#` sits in a folder name, or the file name has
    /// more than one run of `#`.
    pub fn parse(path: &Path) -> Result<Option<FramePattern>, String> {
        let shown = path.display();
        let folder = path.parent().map(Path::to_path_buf).unwrap_or_default();
        if folder.to_string_lossy().contains('#') {
            return Err(format!(
                "{shown}: the frame number (`#`) belongs in the file name, not in a folder"
            ));
        }
        let Some(name) = path.file_name().map(|n| n.to_string_lossy().into_owned()) else {
            return Ok(None);
        };
        let Some(start) = name.find('#') else {
            return Ok(None);
        };
        let width = name[start..].bytes().take_while(|&b| b == b'#').count();
        let after = name[start + width..].to_string();
        if after.contains('#') {
            return Err(format!(
                "{shown}: more than one run of `#`: the frame number has one place in the name"
            ));
        }
        Ok(Some(FramePattern {
            folder,
            before: name[..start].to_string(),
            width,
            after,
        }))
    }

    /// The output of frame `frame`: the run of `#` replaced by the frame number, padded
    /// with zeros to the run's width (wider numbers are written whole, as Blender).
    pub fn name(&self, frame: u32) -> PathBuf {
        let file = format!(
            "{}{frame:0width$}{}",
            self.before,
            self.after,
            width = self.width
        );
        self.folder.join(file)
    }
}

/// The output of each frame of `range` for the output name `path`: its pattern, or the
/// name itself for a single frame.
///
/// # Errors
/// The errors of [`FramePattern::parse`]; a range of more than one frame with no `#` in
/// the name (every frame would overwrite the last).
pub fn outputs(path: &Path, range: FrameRange) -> Result<impl Fn(u32) -> PathBuf, String> {
    let pattern = FramePattern::parse(path)?;
    if pattern.is_none() && !range.is_single() {
        return Err(format!(
            "{}: --frames gives {} frames but the output name has no `#` for the frame number (e.g. shot_####.exr)",
            path.display(),
            range.len()
        ));
    }
    let literal = path.to_path_buf();
    Ok(move |f| match &pattern {
        Some(p) => p.name(f),
        None => literal.clone(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_single_and_stepped() {
        let r = parse_frames("1-48").unwrap();
        assert_eq!((r.first, r.last, r.step, r.len()), (1, 48, 1, 48));
        assert_eq!(r.iter().count(), 48);
        let r = parse_frames("7").unwrap();
        assert!(r.is_single());
        assert_eq!(r.iter().collect::<Vec<_>>(), vec![7]);
        let r = parse_frames("1-10x3").unwrap();
        assert_eq!(r.iter().collect::<Vec<_>>(), vec![1, 4, 7, 10]);
        assert_eq!(r.len(), 4);
        let r = parse_frames("2-9x4").unwrap();
        assert_eq!(r.iter().collect::<Vec<_>>(), vec![2, 6]);
        assert_eq!(r.len(), 2);
        assert_eq!(parse_frames("5-5").unwrap().len(), 1);
        assert_eq!(parse_frames(" 0-1 ").unwrap().len(), 2);
        let top = parse_frames(&format!("{}", u32::MAX)).unwrap();
        assert_eq!(top.iter().collect::<Vec<_>>(), vec![u32::MAX]);
        assert_eq!(parse_frames("1-1000000").unwrap().len(), MAX_FRAMES);
        assert_eq!(parse_frames("0-3999999x4").unwrap().len(), MAX_FRAMES);
        let e = parse_frames("1-1000001").unwrap_err();
        assert!(
            e.contains("1000001 frames") && e.contains("at most 1000000"),
            "{e}"
        );
        assert!(parse_frames("0-4294967295").is_err());
    }

    #[test]
    fn bad_ranges_name_the_flag() {
        for bad in [
            "",
            "a",
            "-3",
            "3-",
            "5-1",
            "1-4x0",
            "1-4x",
            "x2",
            "7x2",
            "1.5",
            "1-2-3",
            "+4",
            "4294967296",
            "1,2",
        ] {
            let e = parse_frames(bad).unwrap_err();
            assert!(e.contains("--frames") && e.contains("A-B"), "{bad}: {e}");
        }
    }

    #[test]
    fn hashes_become_the_padded_frame_number() {
        let p = FramePattern::parse(Path::new("out/shot_####.exr"))
            .unwrap()
            .unwrap();
        assert_eq!(p.name(7), PathBuf::from("out/shot_0007.exr"));
        assert_eq!(p.name(123_456), PathBuf::from("out/shot_123456.exr"));
        let p = FramePattern::parse(Path::new("#.png")).unwrap().unwrap();
        assert_eq!(p.name(3), PathBuf::from("3.png"));
        assert_eq!(p.name(30), PathBuf::from("30.png"));
        assert_eq!(FramePattern::parse(Path::new("out/shot.exr")), Ok(None));
    }

    #[test]
    fn bad_patterns_are_refused() {
        let e = FramePattern::parse(Path::new("a##/b_#.exr")).unwrap_err();
        assert!(e.contains("not in a folder"), "{e}");
        let e = FramePattern::parse(Path::new("a_##_#.exr")).unwrap_err();
        assert!(e.contains("more than one run"), "{e}");
        let range = parse_frames("1-3").unwrap();
        let e = outputs(Path::new("out.exr"), range).err().unwrap();
        assert!(e.contains("3 frames") && e.contains('#'), "{e}");
        // One frame may go to a plain name.
        let one = outputs(Path::new("out.exr"), parse_frames("7").unwrap()).unwrap();
        assert_eq!(one(7), PathBuf::from("out.exr"));
        let many = outputs(Path::new("f_##.png"), range).unwrap();
        assert_eq!(many(2), PathBuf::from("f_02.png"));
    }
}

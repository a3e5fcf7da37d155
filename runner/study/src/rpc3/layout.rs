//! Where each sample lives in the data section.
//!
//! Samples are cut into frames of PTS_PER_FRAME points, and frames into groups of
//! PTS_PER_GROUP points. The file stores group after group; inside a group, channel after
//! channel, each as PTS_PER_GROUP consecutive points ("demultiplexed by group"). FRAMES
//! counts the frames holding data; the last group is stored whole, padded.

/// The geometry of a time-history data section.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Layout {
    pub channels: usize,
    pub pts_per_frame: usize,
    pub pts_per_group: usize,
    pub frames: usize,
}

impl Layout {
    /// The layout that holds `samples` points per channel.
    /// Requires `pts_per_frame >= 1` and `pts_per_group` a multiple of it.
    pub fn for_samples(channels: usize, pts_per_frame: usize, pts_per_group: usize, samples: usize) -> Layout {
        Layout { channels, pts_per_frame, pts_per_group, frames: samples.div_ceil(pts_per_frame) }
    }

    pub fn frames_per_group(&self) -> usize {
        self.pts_per_group / self.pts_per_frame
    }

    pub fn groups(&self) -> usize {
        self.frames.div_ceil(self.frames_per_group())
    }

    /// Points per channel the frames hold (FRAMES × PTS_PER_FRAME), `None` on overflow.
    pub fn frame_points(&self) -> Option<usize> {
        self.frames.checked_mul(self.pts_per_frame)
    }

    /// Points per channel physically stored, including the padded rest of the last group.
    pub fn stored_points(&self) -> Option<usize> {
        self.groups().checked_mul(self.pts_per_group)
    }

    /// Bytes of one whole group over all channels, `None` on overflow.
    pub fn group_bytes(&self, sample_bytes: usize) -> Option<usize> {
        self.pts_per_group.checked_mul(self.channels)?.checked_mul(sample_bytes)
    }

    /// Bytes of the data section, `None` on overflow.
    pub fn data_bytes(&self, sample_bytes: usize) -> Option<usize> {
        self.group_bytes(sample_bytes)?.checked_mul(self.groups())
    }

    /// Index, in samples from the start of the data section, of `channel`'s point `point`.
    /// Valid for `point < stored_points()`.
    pub fn index(&self, channel: usize, point: usize) -> usize {
        let group = point / self.pts_per_group;
        (group * self.channels + channel) * self.pts_per_group + point % self.pts_per_group
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn two_channels_two_frames_per_group_known_positions() {
        // 2 channels, frames of 2 points, groups of 4 points, 7 samples → 4 frames, 2 groups.
        let layout = Layout::for_samples(2, 2, 4, 7);
        assert_eq!((layout.frames, layout.frames_per_group(), layout.groups()), (4, 2, 2));
        assert_eq!(layout.stored_points(), Some(8));
        assert_eq!(layout.data_bytes(2), Some(32));
        // Group 0: ch0 points 0..4, then ch1 points 0..4; group 1: ch0 4..8, ch1 4..8.
        let order: Vec<(usize, usize)> = (0..16)
            .map(|i| (0..2).flat_map(|c| (0..8).map(move |p| (c, p))).find(|&(c, p)| layout.index(c, p) == i).unwrap())
            .collect();
        assert_eq!(
            order,
            [
                (0, 0),
                (0, 1),
                (0, 2),
                (0, 3),
                (1, 0),
                (1, 1),
                (1, 2),
                (1, 3),
                (0, 4),
                (0, 5),
                (0, 6),
                (0, 7),
                (1, 4),
                (1, 5),
                (1, 6),
                (1, 7)
            ]
        );
    }

    #[test]
    fn partial_last_group_is_stored_whole() {
        // 5 frames of 4 points, 4 frames per group → 2 groups, the second with one frame of data.
        let layout = Layout::for_samples(3, 4, 16, 18);
        assert_eq!((layout.frames, layout.groups()), (5, 2));
        assert_eq!(layout.frame_points(), Some(20));
        assert_eq!(layout.stored_points(), Some(32));
        assert_eq!(layout.data_bytes(4), Some(2 * 16 * 3 * 4));
    }

    #[test]
    fn overflow_is_detected_not_wrapped() {
        let layout = Layout { channels: usize::MAX / 2, pts_per_frame: 1024, pts_per_group: 2048, frames: 4 };
        assert_eq!(layout.data_bytes(2), None);
    }
}

//! Undo and redo of pose edits.
//!
//! [`History`] keeps the last *committed* value and two stacks. The viewer calls
//! [`History::observe`] once a frame with the current pose and whether the edit has settled (no
//! mouse button held): a settled value that differs from the committed one pushes the committed
//! one on the undo stack and clears the redo stack. So a whole drag, or a slider held for a
//! hundred frames, is one step. [`History::undo`] and [`History::redo`] return the value to put
//! back. The stacks are capped; the oldest entries fall off.

/// Undo/redo stacks for values of type `T`.
#[derive(Debug, Clone, PartialEq)]
pub struct History<T> {
    undo: Vec<T>,
    redo: Vec<T>,
    committed: T,
    cap: usize,
}

impl<T: Clone + PartialEq> History<T> {
    /// Most steps kept.
    pub const DEFAULT_CAP: usize = 200;

    /// An empty history starting at `initial`.
    pub fn new(initial: T) -> Self {
        Self {
            undo: Vec::new(),
            redo: Vec::new(),
            committed: initial,
            cap: Self::DEFAULT_CAP,
        }
    }

    /// Forgets everything and starts again at `initial` (a new robot or scene).
    pub fn reset(&mut self, initial: T) {
        self.undo.clear();
        self.redo.clear();
        self.committed = initial;
    }

    /// Records `current` as a step when `settled` and different from the last committed value.
    pub fn observe(&mut self, current: &T, settled: bool) {
        if settled && *current != self.committed {
            let old = std::mem::replace(&mut self.committed, current.clone());
            self.undo.push(old);
            if self.undo.len() > self.cap {
                self.undo.remove(0);
            }
            self.redo.clear();
        }
    }

    /// The value before the last step, or `None` when there is nothing to undo. An unsettled
    /// edit (`current` differs from the committed value) is first committed, then undone.
    pub fn undo(&mut self, current: &T) -> Option<T> {
        self.observe(current, true);
        let prev = self.undo.pop()?;
        let now = std::mem::replace(&mut self.committed, prev.clone());
        self.redo.push(now);
        Some(prev)
    }

    /// The value undone last, or `None`.
    pub fn redo(&mut self) -> Option<T> {
        let next = self.redo.pop()?;
        let now = std::mem::replace(&mut self.committed, next.clone());
        self.undo.push(now);
        Some(next)
    }

    /// Steps that can be undone.
    pub fn undo_len(&self) -> usize {
        self.undo.len()
    }

    /// Steps that can be redone.
    pub fn redo_len(&self) -> usize {
        self.redo.len()
    }
}

#[cfg(test)]
mod tests {
    use super::History;

    #[test]
    fn a_drag_is_one_step_and_redo_is_cleared_by_a_new_edit() {
        let mut h = History::new(0);
        // A drag through 1, 2, 3 with the button held, released at 3.
        for v in [1, 2, 3] {
            h.observe(&v, false);
        }
        h.observe(&3, true);
        h.observe(&5, true);
        assert_eq!(h.undo_len(), 2);
        assert_eq!(h.undo(&5), Some(3));
        assert_eq!(h.undo(&3), Some(0));
        assert_eq!(h.undo(&0), None);
        assert_eq!(h.redo(), Some(3));
        assert_eq!(h.redo(), Some(5));
        assert_eq!(h.redo(), None);
        assert_eq!(h.undo(&5), Some(3));
        h.observe(&9, true);
        assert_eq!(h.redo_len(), 0);
        assert_eq!(h.undo(&9), Some(3));
    }

    #[test]
    fn undo_during_an_unsettled_edit_returns_to_the_start_of_it() {
        let mut h = History::new(0);
        h.observe(&4, false);
        assert_eq!(h.undo(&4), Some(0));
        assert_eq!(h.redo(), Some(4));
    }

    #[test]
    fn the_stack_is_capped() {
        let mut h = History::new(0usize);
        for v in 1..=(History::<usize>::DEFAULT_CAP + 50) {
            h.observe(&v, true);
        }
        assert_eq!(h.undo_len(), History::<usize>::DEFAULT_CAP);
    }
}

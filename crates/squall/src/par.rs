//! Data parallelism: rayon's iterators with the `parallel` feature (on by default), or the
//! same calls run in order without it. squall's parallel loops give the same bits whatever
//! the thread count (every result is computed alone and combined in index order), so the
//! serial form is the same computation on one thread.

#[cfg(feature = "parallel")]
pub(crate) use rayon::prelude::*;
#[cfg(not(feature = "parallel"))]
pub(crate) use serial::*;

#[cfg(not(feature = "parallel"))]
mod serial {
    /// `into_par_iter` as `into_iter`.
    pub(crate) trait IntoParallelIterator: IntoIterator + Sized {
        fn into_par_iter(self) -> Self::IntoIter {
            self.into_iter()
        }
    }
    impl<T: IntoIterator> IntoParallelIterator for T {}

    /// `par_chunks_mut` as `chunks_mut`.
    pub(crate) trait ParallelSliceMut<T> {
        fn par_chunks_mut(&mut self, chunk: usize) -> std::slice::ChunksMut<'_, T>;
    }
    impl<T> ParallelSliceMut<T> for [T] {
        fn par_chunks_mut(&mut self, chunk: usize) -> std::slice::ChunksMut<'_, T> {
            self.chunks_mut(chunk)
        }
    }

    /// rayon's `for_each_init`: one state from `init`, then every item in order.
    pub(crate) trait ForEachInit: Iterator + Sized {
        fn for_each_init<S, I: Fn() -> S, F: Fn(&mut S, Self::Item)>(self, init: I, f: F) {
            let mut state = init();
            for item in self {
                f(&mut state, item);
            }
        }
    }
    impl<It: Iterator> ForEachInit for It {}
}

//! Walker models.

/// Run `$body` with the const `$N` equal to `$n`, one of the sizes listed
/// (monomorphised dual passes; callers validate the size, and any other
/// value runs as the last listed).
macro_rules! with_const {
    ($n:expr, $N:ident in [$last:literal] => $body:expr) => {{
        const $N: usize = $last;
        $body
    }};
    ($n:expr, $N:ident in [$first:literal, $($rest:literal),+] => $body:expr) => {
        if $n == $first {
            const $N: usize = $first;
            $body
        } else {
            with_const!($n, $N in [$($rest),+] => $body)
        }
    };
}

pub mod described;
pub mod described3d;
pub mod planar;
pub mod presets;
pub mod rimless;
pub mod simplest;
pub mod walker2d;
pub mod walker3d;

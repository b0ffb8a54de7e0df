//! `placelearn train --two-level` and `recognize --two-level` on the built binary (issue 25
//! part 5): the library holds the generalised grids, recognition says which level decided, and
//! a library without them is a clear error.

#[macro_use]
mod common;

use common::{TempDir, fails, office, ok};

#[test]
fn a_two_level_library_says_which_level_decided_and_a_plain_one_is_refused() {
    let dir = TempDir::new("two-level");
    let (two, one) = (dir.file("two.lib"), dir.file("one.lib"));
    let out = ok(args!(
        "train {} -o {} --cases-per-place 2 --places lower-left-room,upper-left-room --two-level",
        office(),
        two
    ));
    assert!(out.contains("and a generalised grid per place"), "{out}");
    ok(args!(
        "train {} -o {} --cases-per-place 2 --places lower-left-room,upper-left-room",
        office(),
        one
    ));
    let bytes = std::fs::read(&two).unwrap();
    let library = placelearn_learner::PlaceLibrary::from_bytes(&bytes).unwrap();
    assert_eq!(library.generalised().len(), 2);
    for mode in ["extra-case", "prior", "attention"] {
        let out = ok(args!(
            "recognize {} --environment {} --place lower-left-room --index 5 --two-level {}",
            two,
            office(),
            mode
        ));
        assert!(out.contains("decided by "), "{mode}: {out}");
    }
    let plain = ok(args!(
        "recognize {} --environment {} --place lower-left-room --index 5",
        two,
        office()
    ));
    assert!(plain.contains("decided by a case (cases only"), "{plain}");
    let without = ok(args!(
        "recognize {} --environment {} --place lower-left-room --index 5",
        one,
        office()
    ));
    assert!(!without.contains("decided by"), "{without}");
    let err = fails(args!(
        "recognize {} --environment {} --place lower-left-room --index 5 --two-level prior",
        one,
        office()
    ));
    assert!(
        err.contains("holds no generalised grids") && err.contains("--two-level"),
        "{err}"
    );
    let err = fails(args!(
        "recognize {} --environment {} --place lower-left-room --index 5 --two-level prior --prior-places 0",
        two,
        office()
    ));
    assert!(
        err.contains("--prior-places 0: allowed range is 1 to"),
        "{err}"
    );
}

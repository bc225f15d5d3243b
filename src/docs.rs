//! The reference documents, readable in the API docs: the specification every formula, sign
//! convention and claim comes from ([`spec`]), and the proofs of the claims ([`proofs`]).
//!
//! Doc comments across the crate cite them as "SPEC §N" and "proofs/NAME.md"; both are here,
//! verbatim. The Markdown is theirs (they cite the papers as \[M\], \[H\], \[G\] and \[N\],
//! which are not links), so rustdoc's link check is off for this module alone.
#![allow(rustdoc::broken_intra_doc_links)]

#[doc = include_str!("../docs/SPEC.md")]
pub mod spec {}

/// The proofs of SPEC's claims and of the formulas the code relies on, one page per file of
/// the repository's `proofs/` folder; [`proofs::readme`] is the index.
pub mod proofs {
    #[doc = include_str!("../proofs/C1.md")]
    pub mod c1 {}
    #[doc = include_str!("../proofs/C10.md")]
    pub mod c10 {}
    #[doc = include_str!("../proofs/C11.md")]
    pub mod c11 {}
    #[doc = include_str!("../proofs/C12.md")]
    pub mod c12 {}
    #[doc = include_str!("../proofs/C13.md")]
    pub mod c13 {}
    #[doc = include_str!("../proofs/C14.md")]
    pub mod c14 {}
    #[doc = include_str!("../proofs/C15.md")]
    pub mod c15 {}
    #[doc = include_str!("../proofs/C2.md")]
    pub mod c2 {}
    #[doc = include_str!("../proofs/C3.md")]
    pub mod c3 {}
    #[doc = include_str!("../proofs/C4.md")]
    pub mod c4 {}
    #[doc = include_str!("../proofs/C5.md")]
    pub mod c5 {}
    #[doc = include_str!("../proofs/C6.md")]
    pub mod c6 {}
    #[doc = include_str!("../proofs/C7.md")]
    pub mod c7 {}
    #[doc = include_str!("../proofs/C8.md")]
    pub mod c8 {}
    #[doc = include_str!("../proofs/C9.md")]
    pub mod c9 {}
    #[doc = include_str!("../proofs/README.md")]
    pub mod readme {}
    #[doc = include_str!("../proofs/gradient.md")]
    pub mod gradient {}
    #[doc = include_str!("../proofs/half_edge_integrals.md")]
    pub mod half_edge_integrals {}
    #[doc = include_str!("../proofs/rational_form.md")]
    pub mod rational_form {}
    #[doc = include_str!("../proofs/sizing.md")]
    pub mod sizing {}
    #[doc = include_str!("../proofs/static_filter.md")]
    pub mod static_filter {}
    #[doc = include_str!("../proofs/theory_family.md")]
    pub mod theory_family {}
}

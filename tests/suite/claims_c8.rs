//! C8: the kernel of (6,0) in the [M] Figure 5.1 mesh, exactly.

use hotmesh::landscape::kernel;
use hotmesh::scalar::Exact;
use hotmesh::testmeshes::{fig51, FIG51_FREE};

#[test]
fn kernel_of_fig51_is_exact() {
    let k = kernel::<Exact>(&fig51(), FIG51_FREE).unwrap().vertices;
    let expected = [
        [Exact::ratio(4, 1), Exact::ratio(0, 1)],
        [Exact::ratio(16, 3), Exact::ratio(-1, 3)],
        [Exact::ratio(8, 1), Exact::ratio(0, 1)],
        [Exact::ratio(16, 3), Exact::ratio(1, 3)],
    ];
    println!("kernel: {:?}", k.iter().map(|p| [p[0].to_fraction_string(), p[1].to_fraction_string()]).collect::<Vec<_>>());
    assert_eq!(k.len(), 4);
    // Counter-clockwise, starting anywhere.
    let s = (0..4).find(|&s| k[s] == expected[0]).expect("(4,0) is a kernel vertex");
    for i in 0..4 {
        assert_eq!(k[(s + i) % 4], expected[i]);
    }
    let v = hotmesh::study::claims::c8::verdict(&hotmesh::study::claims::c8::kernel());
    assert!(v.pass, "{:#?}", v.reasons);
}

//! Typed indices, so a vertex can never be mixed up with a triangle or an edge.

macro_rules! id_type {
    ($(#[$m:meta])* $name:ident) => {
        $(#[$m])*
        #[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Default)]
        #[derive(serde::Serialize, serde::Deserialize)]
        #[serde(transparent)]
        pub struct $name(pub u32);

        impl $name {
            /// The index as a `usize`, for slices.
            #[inline(always)]
            pub fn index(self) -> usize {
                self.0 as usize
            }
            /// The id of index `i` (below 2³²: the constructors of meshes and triangulations
            /// refuse more).
            #[inline(always)]
            pub fn new(i: usize) -> Self {
                debug_assert!(i <= u32::MAX as usize, "an index beyond 32 bits");
                $name(i as u32)
            }
        }

        impl std::fmt::Display for $name {
            fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                write!(f, "{}", self.0)
            }
        }
    };
}

id_type!(
    /// A vertex of a mesh (0-based).
    VertexId
);
id_type!(
    /// A triangle of a mesh (0-based).
    TriangleId
);
id_type!(
    /// An undirected edge of a mesh (0-based).
    EdgeId
);

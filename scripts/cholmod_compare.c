/* CHOLMOD on the DEC Poisson matrix hotmesh exports, for the side-by-side in
 * scripts/cholmod_compare.sh: for each ordering (AMD, METIS, CHOLMOD's own nested dissection),
 * the analysis time, the exact nnz(L) of the analysis (Common->lnz, counted before supernodes
 * are amalgamated: the same count as hotmesh's factor_nnz), the numeric factorization and the
 * solve, with the relative residual. One thread is the caller's business (OMP/BLAS variables).
 *
 *     cholmod_compare MATRIX.mtx RHS.txt
 */
#include <cholmod.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

static double now(void) {
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec + 1e-9 * t.tv_nsec;
}

int main(int argc, char **argv) {
    if (argc != 3) {
        fprintf(stderr, "usage: %s MATRIX.mtx RHS.txt\n", argv[0]);
        return 2;
    }
    cholmod_common c;
    cholmod_start(&c);
    FILE *f = fopen(argv[1], "r");
    if (!f) { perror(argv[1]); return 2; }
    double t = now();
    cholmod_sparse *A = cholmod_read_sparse(f, &c);
    fclose(f);
    if (!A) { fprintf(stderr, "%s: cannot read\n", argv[1]); return 2; }
    double t_read = now() - t;
    cholmod_dense *b = cholmod_zeros(A->nrow, 1, CHOLMOD_REAL, &c);
    FILE *g = fopen(argv[2], "r");
    if (!g) { perror(argv[2]); return 2; }
    double *bx = b->x;
    for (size_t i = 0; i < A->nrow; i++) {
        if (fscanf(g, "%lf", &bx[i]) != 1) { fprintf(stderr, "%s: short\n", argv[2]); return 2; }
    }
    fclose(g);
    printf("{\"n\": %zu, \"nnz_lower\": %zu, \"read_s\": %.3f, \"orderings\": [\n", A->nrow, cholmod_nnz(A, &c), t_read);
    const int orderings[] = {CHOLMOD_AMD, CHOLMOD_METIS, CHOLMOD_NESDIS};
    const char *names[] = {"amd", "metis", "nesdis"};
    for (int k = 0; k < 3; k++) {
        c.nmethods = 1;
        c.method[0].ordering = orderings[k];
        c.postorder = 1;
        t = now();
        cholmod_factor *L = cholmod_analyze(A, &c);
        double t_analyse = now() - t;
        if (!L) { fprintf(stderr, "%s: analysis failed\n", names[k]); continue; }
        double lnz = c.lnz;
        t = now();
        int ok = cholmod_factorize(A, L, &c);
        double t_factor = now() - t;
        t = now();
        cholmod_dense *x = cholmod_solve(CHOLMOD_A, L, b, &c);
        double t_solve = now() - t;
        /* r = b - A x */
        cholmod_dense *r = cholmod_copy_dense(b, &c);
        double one[2] = {1, 0}, minus[2] = {-1, 0};
        cholmod_sdmult(A, 0, minus, one, x, r, &c);
        double res = cholmod_norm_dense(r, 2, &c) / cholmod_norm_dense(b, 2, &c);
        printf("  {\"ordering\": \"%s\", \"analyse_s\": %.3f, \"nnz_L\": %.0f, \"stored_L\": %zu, \"factor_s\": %.3f, "
               "\"solve_s\": %.3f, \"solver_s\": %.3f, \"residual\": %.1e, \"ok\": %d}%s\n",
               names[k], t_analyse, lnz, (size_t)(L->is_super ? L->xsize : L->nzmax), t_factor, t_solve,
               t_analyse + t_factor + t_solve, res, ok && c.status == CHOLMOD_OK, k < 2 ? "," : "");
        cholmod_free_dense(&r, &c);
        cholmod_free_dense(&x, &c);
        cholmod_free_factor(&L, &c);
    }
    printf("]}\n");
    cholmod_free_dense(&b, &c);
    cholmod_free_sparse(&A, &c);
    cholmod_finish(&c);
    return 0;
}

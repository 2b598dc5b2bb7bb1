// Uniform refinement and limit by OpenSubdiv's own library, for tests/core/test_opensubdiv_reference.py.
// Build (Debian: apt-get install libosd-dev):  g++ -O2 -o osd_refine osd_refine.cpp -losdCPU
// stdin: scheme(0 catmark, 1 loop) boundary(0 none, 1 edge-and-corner, 2 edge-only)
//        crease(0 uniform, 1 chaikin) levels limit(0/1); nv nf; points; faces as "k i0 .. ik-1";
//        n creases "i j s"; n corners "v s"; n holes and the hole faces.
// stdout: n, the n points of the last level, then (limit) n lines "position du dv".
// stderr: "holes H of F" at the last level.
#include <opensubdiv/far/topologyDescriptor.h>
#include <opensubdiv/far/primvarRefiner.h>
#include <cstdio>
#include <vector>
using namespace OpenSubdiv;
struct V {
    double p[3];
    void Clear(void* = 0) { p[0] = p[1] = p[2] = 0; }
    void AddWithWeight(V const& s, double w) { for (int i = 0; i < 3; i++) p[i] += w * s.p[i]; }
};
int main() {
    int scheme, bnd, crease, levels, limit;
    if (scanf("%d %d %d %d %d", &scheme, &bnd, &crease, &levels, &limit) != 5) return 1;
    int nv, nf; scanf("%d %d", &nv, &nf);
    std::vector<V> pts(nv);
    for (int i = 0; i < nv; i++) scanf("%lf %lf %lf", &pts[i].p[0], &pts[i].p[1], &pts[i].p[2]);
    std::vector<int> sizes(nf), idx;
    for (int f = 0; f < nf; f++) { scanf("%d", &sizes[f]); for (int k = 0; k < sizes[f]; k++) { int v; scanf("%d", &v); idx.push_back(v); } }
    int nc; scanf("%d", &nc); std::vector<int> cp(2 * nc); std::vector<float> cw(nc);
    for (int i = 0; i < nc; i++) scanf("%d %d %f", &cp[2 * i], &cp[2 * i + 1], &cw[i]);
    int nk; scanf("%d", &nk); std::vector<int> kv(nk); std::vector<float> kw(nk);
    for (int i = 0; i < nk; i++) scanf("%d %f", &kv[i], &kw[i]);
    int nh; scanf("%d", &nh); std::vector<int> hv(nh);
    for (int i = 0; i < nh; i++) scanf("%d", &hv[i]);
    Far::TopologyDescriptor d;
    d.numVertices = nv; d.numFaces = nf; d.numVertsPerFace = sizes.data(); d.vertIndicesPerFace = idx.data();
    d.numCreases = nc; d.creaseVertexIndexPairs = cp.data(); d.creaseWeights = cw.data();
    d.numCorners = nk; d.cornerVertexIndices = kv.data(); d.cornerWeights = kw.data();
    d.numHoles = nh; d.holeIndices = hv.data();
    Sdc::Options o;
    o.SetVtxBoundaryInterpolation(bnd == 0 ? Sdc::Options::VTX_BOUNDARY_NONE : bnd == 1 ? Sdc::Options::VTX_BOUNDARY_EDGE_AND_CORNER : Sdc::Options::VTX_BOUNDARY_EDGE_ONLY);
    o.SetCreasingMethod(crease ? Sdc::Options::CREASE_CHAIKIN : Sdc::Options::CREASE_UNIFORM);
    Far::TopologyRefiner* r = Far::TopologyRefinerFactory<Far::TopologyDescriptor>::Create(d,
        Far::TopologyRefinerFactory<Far::TopologyDescriptor>::Options(scheme ? Sdc::SCHEME_LOOP : Sdc::SCHEME_CATMARK, o));
    Far::TopologyRefiner::UniformOptions uo(levels); uo.fullTopologyInLastLevel = true;
    r->RefineUniform(uo);
    std::vector<V> cur = pts;
    Far::PrimvarRefinerReal<double> pr(*r);
    for (int l = 1; l <= levels; l++) {
        std::vector<V> nxt(r->GetLevel(l).GetNumVertices());
        V* s = cur.data(); V* t = nxt.data();
        pr.Interpolate(l, s, t);
        cur.swap(nxt);
    }
    int n = (int)cur.size();
    { int holes = 0; Far::TopologyLevel const & lv = r->GetLevel(levels); for (int f = 0; f < lv.GetNumFaces(); f++) holes += lv.IsFaceHole(f); fprintf(stderr, "holes %d of %d\n", holes, lv.GetNumFaces()); }
    printf("%d\n", n);
    for (int i = 0; i < n; i++) printf("%.17g %.17g %.17g\n", cur[i].p[0], cur[i].p[1], cur[i].p[2]);
    if (limit) {
        std::vector<V> lp(n), du(n), dv(n);
        V* s = cur.data(); V* a = lp.data(); V* b = du.data(); V* c = dv.data();
        pr.Limit(s, a, b, c);
        for (int i = 0; i < n; i++) printf("%.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g\n",
            lp[i].p[0], lp[i].p[1], lp[i].p[2], du[i].p[0], du[i].p[1], du[i].p[2], dv[i].p[0], dv[i].p[1], dv[i].p[2]);
    }
    return 0;
}

// OpenSubdiv's own library timed on a cage, for benchmarks/bench_opensubdiv.py (same run, same
// machine as ours). Build (Debian: apt-get install libosd-dev):
//     g++ -O2 -o osd_bench osd_bench.cpp -losdCPU
// stdin: levels repeat; nv nf; points; faces as "k i0 .. ik-1" (Catmull-Clark, edge-only).
// stdout: one line of JSON, best-of-repeat seconds for
//   refine_interpolate: topology (factory + RefineUniform) and PrimvarRefiner::Interpolate, double
//   interpolate: Interpolate alone (topology kept), double
//   limit: Interpolate + PrimvarRefiner::Limit (positions and both tangents), double
//   stencil_table: building the composed uniform stencil table of the last level
//   stencils_double: StencilTable::UpdateValues on double points
//   stencils_float: Osd::CpuEvaluator::EvalStencils on float points (OpenSubdiv's usual route)
#include <opensubdiv/far/topologyDescriptor.h>
#include <opensubdiv/far/primvarRefiner.h>
#include <opensubdiv/far/stencilTableFactory.h>
#include <opensubdiv/osd/cpuEvaluator.h>
#include <opensubdiv/osd/bufferDescriptor.h>
#include <chrono>
#include <cstdio>
#include <vector>
#include <algorithm>
using namespace OpenSubdiv;
struct V {
    double p[3];
    void Clear(void* = 0) { p[0] = p[1] = p[2] = 0; }
    void AddWithWeight(V const& s, double w) { for (int i = 0; i < 3; i++) p[i] += w * s.p[i]; }
    void AddWithWeight(V const& s, float w) { for (int i = 0; i < 3; i++) p[i] += w * s.p[i]; }
};
static double now() {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
int main() {
    int levels, repeat, nv, nf;
    if (scanf("%d %d %d %d", &levels, &repeat, &nv, &nf) != 4) return 1;
    std::vector<V> pts(nv);
    for (int i = 0; i < nv; i++) scanf("%lf %lf %lf", &pts[i].p[0], &pts[i].p[1], &pts[i].p[2]);
    std::vector<int> sizes(nf), idx;
    for (int f = 0; f < nf; f++) { scanf("%d", &sizes[f]); for (int k = 0; k < sizes[f]; k++) { int v; scanf("%d", &v); idx.push_back(v); } }
    Far::TopologyDescriptor d;
    d.numVertices = nv; d.numFaces = nf; d.numVertsPerFace = sizes.data(); d.vertIndicesPerFace = idx.data();
    Sdc::Options o;
    o.SetVtxBoundaryInterpolation(Sdc::Options::VTX_BOUNDARY_EDGE_ONLY);
    typedef Far::TopologyRefinerFactory<Far::TopologyDescriptor> Factory;
    double best_ri = 1e30, best_i = 1e30, best_l = 1e30, best_st = 1e30, best_sd = 1e30, best_sf = 1e30;
    int n_out = 0;
    for (int r = 0; r < repeat; r++) {
        double t0 = now();
        Far::TopologyRefiner* ref = Factory::Create(d, Factory::Options(Sdc::SCHEME_CATMARK, o));
        Far::TopologyRefiner::UniformOptions uo(levels); uo.fullTopologyInLastLevel = true;
        ref->RefineUniform(uo);
        Far::PrimvarRefinerReal<double> pr(*ref);
        std::vector<V> cur = pts, nxt;
        for (int l = 1; l <= levels; l++) {
            nxt.resize(ref->GetLevel(l).GetNumVertices());
            V* s = cur.data(); V* t = nxt.data();
            pr.Interpolate(l, s, t);
            cur.swap(nxt);
        }
        best_ri = std::min(best_ri, now() - t0);
        n_out = (int)cur.size();
        t0 = now();
        cur = pts;
        for (int l = 1; l <= levels; l++) {
            nxt.resize(ref->GetLevel(l).GetNumVertices());
            V* s = cur.data(); V* t = nxt.data();
            pr.Interpolate(l, s, t);
            cur.swap(nxt);
        }
        best_i = std::min(best_i, now() - t0);
        t0 = now();
        cur = pts;
        for (int l = 1; l <= levels; l++) {
            nxt.resize(ref->GetLevel(l).GetNumVertices());
            V* s = cur.data(); V* t = nxt.data();
            pr.Interpolate(l, s, t);
            cur.swap(nxt);
        }
        std::vector<V> lp(cur.size()), du(cur.size()), dv(cur.size());
        { V* s = cur.data(); V* a = lp.data(); V* b = du.data(); V* c = dv.data();
          pr.Limit(s, a, b, c); }
        best_l = std::min(best_l, now() - t0);
        t0 = now();
        Far::StencilTableFactory::Options so;
        so.generateIntermediateLevels = false;
        so.generateOffsets = true;
        Far::StencilTable const* st = Far::StencilTableFactory::Create(*ref, so);
        best_st = std::min(best_st, now() - t0);
        std::vector<V> out(st->GetNumStencils());
        t0 = now();
        st->UpdateValues(pts.data(), out.data());
        best_sd = std::min(best_sd, now() - t0);
        std::vector<float> src(3 * nv), dst(3 * st->GetNumStencils());
        for (int i = 0; i < nv; i++) for (int k = 0; k < 3; k++) src[3 * i + k] = (float)pts[i].p[k];
        Osd::BufferDescriptor sd(0, 3, 3), dd(0, 3, 3);
        t0 = now();
        Osd::CpuEvaluator::EvalStencils(src.data(), sd, dst.data(), dd, &st->GetSizes()[0],
                                        &st->GetOffsets()[0], &st->GetControlIndices()[0],
                                        &st->GetWeights()[0], 0, st->GetNumStencils());
        best_sf = std::min(best_sf, now() - t0);
        delete st;
        delete ref;
    }
    printf("{\"points\": %d, \"refine_interpolate\": %.6g, \"interpolate\": %.6g, \"limit\": %.6g, "
           "\"stencil_table\": %.6g, \"stencils_double\": %.6g, \"stencils_float\": %.6g}\n",
           n_out, best_ri, best_i, best_l, best_st, best_sd, best_sf);
    return 0;
}

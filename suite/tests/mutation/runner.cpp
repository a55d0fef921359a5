// glint_mutation: the mutation self-test (issue 14). Runs `glint check SCENES --json` under
// libglint_mutate.so (interposer.cpp) once per mutant of mutants.h and framebuffer format, prints
// the kill table (which mutants some scene catches, how many scenes, the first) and the smallest
// perturbation each sensitivity ladder catches, and asserts:
//   - unmutated, the catalogue passes, and passes with the same max error on every scene with the
//     interposer loaded and no mutant (the interposer is a pure pass-through);
//   - float kills every mutant not proven equivalent; rgba8 kills every such mutant of one 8-bit
//     level or more (Magnitude::lsb);
//   - the +1-level red driver fails in rgba8 on more than half of the lit scenes;
//   - every ladder's first rung (× 1 ± 1/2) is killed in float and rgba8;
//   - an equivalent mutant leaves every scene's max error unchanged (its proof, checked);
//   - no mutant is broken (did not apply, crashed glint, made a scene unreadable).
// --table prints the same without failing on those assertions (exit 0 unless a run broke).
//
// Ladders are searched by bisection on k (assuming a larger perturbation is caught whenever a
// smaller one is, which --full-ladders checks by running every rung).
#include "mutants.h"

#include "glint/suite/golden.h"
#include "glint/suite/run_compare.h"
#include "glint/suite/scene_loader.h"

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <regex>
#include <set>
#include <string>
#include <vector>

extern char** environ;

namespace glint::mutation {
namespace {
namespace fs = std::filesystem;

struct Options {
    std::string glint = GLINT_CLI, interposer = GLINT_MUTATE_LIB, scenes = GLINT_SOURCE_DIR "/scenes";
    std::string backend = "osmesa", only, workDir;
    std::vector<std::string> framebuffers{"float", "rgba8"};
    int jobs = 2;
    bool table = false, fullLadders = false, keep = false;
};

// One scene's result in a run.
struct SceneResult {
    bool success = false;
    std::string outcome;
    std::optional<double> maxError;
};

struct RunResult {
    int exitCode = -1;
    std::map<std::string, SceneResult> scenes;  // by scene key
    std::vector<std::string> order;             // scene keys in run order
    std::string problem;                        // why the run is unusable; empty when it is usable
    std::string log;                            // glint's output file
};

struct Job {
    std::string mutant;  // GLINT_MUTANT; empty: none
    std::string framebuffer;
    bool preload = true;
    std::function<void(const RunResult&)> done;
};

class Pool {
public:
    Pool(const Options& o, fs::path dir) : o_(o), dir_(std::move(dir)) {}
    void add(Job j) { queue_.push_back(std::move(j)); }
    void run() {
        while (!queue_.empty() || !running_.empty()) {
            while (int(running_.size()) < o_.jobs && !queue_.empty()) {
                start(std::move(queue_.front()));
                queue_.pop_front();
            }
            int status = 0;
            const pid_t pid = waitpid(-1, &status, 0);
            if (pid < 0) break;
            const auto it = running_.find(pid);
            if (it == running_.end()) continue;
            Running r = std::move(it->second);
            running_.erase(it);
            RunResult result = finish(r, WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status));
            ++runs_;
            r.job.done(result);
        }
    }
    [[nodiscard]] int runs() const { return runs_; }

private:
    struct Running {
        Job job;
        fs::path json, log;
    };

    void start(Job job) {
        const int serial = serial_++;
        Running r{std::move(job), dir_ / fmt::format("{}.json", serial), dir_ / fmt::format("{}.log", serial)};
        std::vector<std::string> args{o_.glint, "check", o_.scenes, "--backend", o_.backend, "--framebuffer",
                                      r.job.framebuffer, "--json", r.json.string()};
        std::vector<std::string> env;
        for (char** e = environ; *e; ++e) {
            const std::string_view entry(*e);
            if (entry.rfind("LD_PRELOAD=", 0) == 0 || entry.rfind("GLINT_MUTANT=", 0) == 0 ||
                entry.rfind("LP_NUM_THREADS=", 0) == 0)
                continue;
            env.emplace_back(entry);
        }
        env.emplace_back("LP_NUM_THREADS=1");  // the pool runs o_.jobs checks side by side already
        if (r.job.preload) env.push_back("LD_PRELOAD=" + o_.interposer);
        if (!r.job.mutant.empty()) env.push_back("GLINT_MUTANT=" + r.job.mutant);
        std::vector<char*> argv, envp;
        for (std::string& a : args) argv.push_back(a.data());
        argv.push_back(nullptr);
        for (std::string& e : env) envp.push_back(e.data());
        envp.push_back(nullptr);
        posix_spawn_file_actions_t actions;
        posix_spawn_file_actions_init(&actions);
        posix_spawn_file_actions_addopen(&actions, 1, r.log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
        posix_spawn_file_actions_adddup2(&actions, 1, 2);
        pid_t pid = 0;
        const int rc = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), envp.data());
        posix_spawn_file_actions_destroy(&actions);
        if (rc != 0) {
            RunResult failed;
            failed.problem = fmt::format("posix_spawn {} failed: {}", o_.glint, std::strerror(rc));
            r.job.done(failed);
            return;
        }
        running_.emplace(pid, std::move(r));
    }

    RunResult finish(const Running& r, int exitCode) {
        RunResult out;
        out.exitCode = exitCode;
        out.log = r.log.string();
        if (exitCode == kMutantNotApplicable) {
            out.problem = "the mutant did not apply (see " + out.log + ")";
            return out;
        }
        if (exitCode == 3) {
            out.problem = "backend unavailable (see " + out.log + ")";
            return out;
        }
        if (exitCode != 0 && exitCode != 1) {
            out.problem = fmt::format("glint check exited {} (see {})", exitCode, out.log);
            return out;
        }
        try {
            const suite::Run run = suite::readRun(r.json);
            for (const suite::RunCheck& c : run.checks) {
                out.order.push_back(c.scene);
                out.scenes[c.scene] = {c.success, c.outcome, c.maxError};
            }
        } catch (const std::exception& e) {
            out.problem = fmt::format("reading {}: {}", r.json.string(), e.what());
        }
        if (!o_.keep) fs::remove(r.json);
        if (!o_.keep && out.problem.empty()) fs::remove(r.log);
        return out;
    }

    const Options& o_;
    fs::path dir_;
    std::deque<Job> queue_;
    std::map<pid_t, Running> running_;
    int serial_ = 0, runs_ = 0;
};

// A mutant's outcome in one framebuffer format.
struct Kill {
    bool ran = false;
    std::string problem;
    std::vector<std::string> killers;  // scenes that pass unmutated and fail under the mutant
    int backendErrors = 0;             // … of which as BACKEND-ERROR
    std::vector<std::string> changed;  // scenes whose max error or outcome moved (equivalence check)
};

Kill judge(const RunResult& mutated, const RunResult& baseline) {
    Kill k;
    k.ran = true;
    k.problem = mutated.problem;
    if (!k.problem.empty()) return k;
    for (const std::string& key : mutated.order) {
        const SceneResult& m = mutated.scenes.at(key);
        const auto b = baseline.scenes.find(key);
        if (b == baseline.scenes.end()) continue;
        if (b->second.success && !m.success) {
            k.killers.push_back(key);
            if (m.outcome == "BACKEND-ERROR") ++k.backendErrors;
        }
        if (m.outcome != b->second.outcome || m.maxError != b->second.maxError) k.changed.push_back(key);
    }
    if (!k.killers.empty() && k.backendErrors == int(k.killers.size()))
        k.problem = "every kill is a BACKEND-ERROR: the mutant breaks GL instead of shading wrongly (see " +
                    mutated.log + ")";
    return k;
}

std::string describeKill(const Kill& k, std::size_t scenes) {
    if (!k.ran) return "not run";
    if (!k.problem.empty()) return "BROKEN: " + k.problem;
    if (k.killers.empty()) return "survives";
    return fmt::format("killed by {}/{} ({})", k.killers.size(), scenes, k.killers.front());
}

// A ladder's search in one direction and framebuffer format.
struct LadderSearch {
    const LadderInfo* ladder = nullptr;
    int sign = 1;
    std::string framebuffer;
    std::map<int, Kill> rungs;         // k → outcome
    std::optional<int> floorK;         // the largest k caught (bisection), nullopt: k = 1 survives
    std::string problem;
};

std::string rungName(const LadderInfo& l, int sign, int k) {
    return fmt::format("ladder:{}:{}{}", l.name, sign > 0 ? '+' : '-', k);
}

int run(int argc, char** argv) {
    Options o;
    CLI::App app{"glint_mutation: the mutation self-test (kill table, ladders, assertions)"};
    app.add_option("--glint", o.glint, "the glint executable");
    app.add_option("--interposer", o.interposer, "libglint_mutate.so");
    app.add_option("--scenes", o.scenes, "the scene catalogue (a directory or one scene)");
    app.add_option("--backend", o.backend, "glint check --backend (osmesa, osmesa-softpipe)");
    app.add_option("--framebuffer", o.framebuffers, "float and/or rgba8 (default both)")->check(CLI::IsMember({"float", "rgba8"}));
    app.add_option("--only", o.only, "run only the mutants and ladders whose name matches this regex");
    app.add_option("--jobs,-j", o.jobs, "glint checks run side by side")->check(CLI::Range(1, 64));
    app.add_option("--work", o.workDir, "where runs write their JSON and logs (default: a fresh temporary directory)");
    app.add_flag("--table", o.table, "print the kill table without failing on its assertions");
    app.add_flag("--full-ladders", o.fullLadders, "run every ladder rung instead of bisecting");
    app.add_flag("--keep", o.keep, "keep every run's JSON report and log");
    CLI11_PARSE(app, argc, argv);

    const auto t0 = std::chrono::steady_clock::now();
    fs::path dir = o.workDir;
    if (dir.empty()) {
        std::string tmpl = (fs::temp_directory_path() / "glint-mutation-XXXXXX").string();
        if (!mkdtemp(tmpl.data())) {
            fmt::print(stderr, "glint_mutation: mkdtemp failed\n");
            return 2;
        }
        dir = tmpl;
    }
    fs::create_directories(dir);

    // Which scenes are lit: the +1-level assertion counts among them.
    std::set<std::string> lit;
    std::size_t sceneCount = 0;
    {
        std::vector<std::string> files;
        if (fs::is_directory(o.scenes)) {
            for (const auto& e : fs::recursive_directory_iterator(o.scenes))
                if (e.is_regular_file() && e.path().extension() == ".toml") files.push_back(e.path().string());
        } else {
            files.push_back(o.scenes);
        }
        for (const std::string& f : files) {
            try {
                if (suite::loadScene(f).lighting) lit.insert(suite::sceneKey(f));
            } catch (const std::exception& e) {
                fmt::print(stderr, "glint_mutation: {}\n", e.what());
                return 2;
            }
        }
        sceneCount = files.size();
    }

    const std::regex only(o.only.empty() ? std::string(".*") : o.only);
    std::vector<const MutantInfo*> mutants;
    for (const MutantInfo& m : kMutants)
        if (std::regex_search(m.name, only)) mutants.push_back(&m);
    std::vector<const LadderInfo*> ladders;
    for (const LadderInfo& l : kLadders)
        if (std::regex_search(std::string("ladder:") + l.name, only)) ladders.push_back(&l);

    std::vector<std::string> failures;  // the assertions that do not hold
    std::vector<std::string> broken;    // runs that could not be judged
    Pool pool(o, dir);
    std::map<std::string, RunResult> plain, passThrough;  // by framebuffer
    std::map<std::string, std::map<const MutantInfo*, Kill>> kills;  // framebuffer → mutant → kill
    std::vector<std::unique_ptr<LadderSearch>> searches;

    // The baselines first: every mutant is judged against the interposer with no mutant.
    for (const std::string& fb : o.framebuffers) {
        pool.add({"", fb, false, [&, fb](const RunResult& r) { plain[fb] = r; }});
        pool.add({"", fb, true, [&, fb](const RunResult& r) { passThrough[fb] = r; }});
    }
    pool.run();
    for (const std::string& fb : o.framebuffers) {
        for (const auto* r : {&plain[fb], &passThrough[fb]})
            if (!r->problem.empty()) {
                if (r->exitCode == 3) {
                    fmt::print("glint_mutation: {}: skipped\n", r->problem);
                    return 3;
                }
                fmt::print("glint_mutation: the unmutated run ({}) is unusable: {}\n", fb, r->problem);
                return 2;
            }
        for (const std::string& key : plain[fb].order) {
            const SceneResult& a = plain[fb].scenes[key];
            if (!a.success) failures.push_back(fmt::format("unmutated {} run: {} is {}", fb, key, a.outcome));
            const auto b = passThrough[fb].scenes.find(key);
            if (b == passThrough[fb].scenes.end() || b->second.outcome != a.outcome || b->second.maxError != a.maxError)
                failures.push_back(fmt::format("pass-through {}: {} differs from the run without the interposer", fb, key));
        }
        if (plain[fb].order.size() != passThrough[fb].order.size())
            failures.push_back(fmt::format("pass-through {}: {} scenes, without the interposer {}", fb,
                                           passThrough[fb].order.size(), plain[fb].order.size()));
    }

    for (const std::string& fb : o.framebuffers) {
        for (const MutantInfo* m : mutants)
            pool.add({m->name, fb, true, [&, fb, m](const RunResult& r) { kills[fb][m] = judge(r, passThrough[fb]); }});
        for (const LadderInfo* l : ladders)
            for (int sign : {-1, +1}) {
                auto s = std::make_unique<LadderSearch>();
                s->ladder = l;
                s->sign = sign;
                s->framebuffer = fb;
                LadderSearch* search = s.get();
                searches.push_back(std::move(s));
                if (o.fullLadders) {
                    for (int k = 1; k <= kLadderMaxK; ++k)
                        pool.add({rungName(*l, sign, k), fb, true,
                                  [&, search, k, fb](const RunResult& r) { search->rungs[k] = judge(r, passThrough[fb]); }});
                    continue;
                }
                // Bisection: lo is caught, hi is not (kLadderMaxK + 1 stands for "not caught").
                auto lo = std::make_shared<int>(0), hi = std::make_shared<int>(kLadderMaxK + 1);
                auto step = std::make_shared<std::function<void(int)>>();
                *step = [&, search, lo, hi, step, fb](int k) {
                    pool.add({rungName(*search->ladder, search->sign, k), fb, true,
                              [&, search, lo, hi, step, k, fb](const RunResult& r) {
                                  Kill kill = judge(r, passThrough[fb]);
                                  search->rungs[k] = kill;
                                  if (!kill.problem.empty()) {
                                      search->problem = kill.problem;
                                      return;
                                  }
                                  (kill.killers.empty() ? *hi : *lo) = k;
                                  if (*lo == 0) return;  // k = 1 survives: nothing smaller is caught
                                  if (*hi - *lo > 1) (*step)((*lo + *hi) / 2);
                                  else search->floorK = *lo;
                              }});
                };
                (*step)(1);
            }
    }
    pool.run();
    for (auto& s : searches) {
        if (!o.fullLadders) continue;
        for (int k = kLadderMaxK; k >= 1; --k)
            if (!s->rungs[k].killers.empty()) {
                s->floorK = k;
                break;
            }
        for (const auto& [k, kill] : s->rungs)
            if (!kill.problem.empty()) s->problem = kill.problem;
    }

    // The kill table.
    const char* className[] = {"state", "geometry", "shader", "framebuffer"};
    fmt::print("\nkill table: {} mutants, {} scenes ({} lit), backend {}\n", mutants.size(), sceneCount, lit.size(),
               o.backend);
    fmt::print("{:<42} {:<11} {:<6} ", "mutant", "class", "size");
    for (const std::string& fb : o.framebuffers) fmt::print("{:<48} ", fb);
    fmt::print("\n");
    std::map<std::string, std::pair<int, int>> rate;  // framebuffer → (killed, required)
    for (const MutantInfo* m : mutants) {
        const char* proof = equivalenceProof(m->id);
        fmt::print("{:<42} {:<11} {:<6} ", m->name, className[int(m->cls)], m->magnitude == Magnitude::lsb ? ">=1LSB" : "<1LSB");
        for (const std::string& fb : o.framebuffers) {
            const Kill& k = kills[fb][m];
            std::string text = describeKill(k, sceneCount);
            if (proof && k.problem.empty())
                text = k.changed.empty() ? "equivalent (bit-identical)" : "NOT EQUIVALENT: " + k.changed.front();
            fmt::print("{:<48} ", text);
            if (!k.problem.empty()) {
                broken.push_back(fmt::format("{} [{}]: {}", m->name, fb, k.problem));
                continue;
            }
            if (proof) {
                if (!k.changed.empty())
                    failures.push_back(fmt::format("{} [{}] is marked equivalent but changes {} scenes (first {})", m->name,
                                                   fb, k.changed.size(), k.changed.front()));
                continue;
            }
            const bool required = fb == "float" || m->magnitude == Magnitude::lsb;
            if (!required) continue;
            auto& [killed, total] = rate[fb];
            ++total;
            if (!k.killers.empty()) ++killed;
            else failures.push_back(fmt::format("{} [{}] survives: no scene catches it ({})", m->name, fb, m->description));
        }
        fmt::print("\n");
    }
    for (const auto& [fb, r] : rate)
        fmt::print("{}: {} of {} required mutants killed ({:.1f} %){}\n", fb, r.first, r.second,
                   r.second ? 100.0 * r.first / r.second : 100.0,
                   fb == "float" ? " (all not proven equivalent)" : " (all of one level or more)");

    // The +1-level red driver on the lit scenes, in rgba8.
    for (const MutantInfo* m : mutants) {
        if (m->id != MutantId::redPlus1Lsb || !kills.count("rgba8")) continue;
        const Kill& k = kills["rgba8"][m];
        if (!k.problem.empty()) continue;
        const auto litKills = std::count_if(k.killers.begin(), k.killers.end(), [&](const std::string& s) { return lit.count(s) > 0; });
        fmt::print("{} [rgba8] fails {} of {} lit scenes\n", m->name, litKills, lit.size());
        if (2 * std::size_t(litKills) <= lit.size())
            failures.push_back(fmt::format("{} [rgba8] fails only {} of {} lit scenes (a majority is required)", m->name,
                                           litKills, lit.size()));
    }

    // The ladders.
    if (!searches.empty()) {
        fmt::print("\nsmallest perturbation caught per ladder (factor 1 ± 2^-k; normal_angle: 2^-k rad){}\n",
                   o.fullLadders ? "" : ", by bisection on k");
        fmt::print("{:<20} {:<6} {:<5} {:<12} {}\n", "ladder", "fb", "sign", "floor", "first scene at the floor");
    }
    for (const auto& s : searches) {
        std::string floorText = "none (k=1 survives)", scene;
        if (!s->problem.empty()) {
            floorText = "BROKEN";
            broken.push_back(fmt::format("ladder {} {}{}: {}", s->ladder->name, s->framebuffer, s->sign > 0 ? '+' : '-', s->problem));
        } else if (s->floorK) {
            floorText = fmt::format("2^-{} = {:.3g}", *s->floorK, std::ldexp(1.0, -*s->floorK));
            scene = s->rungs[*s->floorK].killers.front();
        }
        fmt::print("{:<20} {:<6} {:<5} {:<12} {}\n", s->ladder->name, s->framebuffer, s->sign > 0 ? "+" : "-", floorText, scene);
        if (s->problem.empty() && !s->floorK)
            failures.push_back(fmt::format("ladder {} [{}] {}: the first rung (× {}) survives", s->ladder->name,
                                           s->framebuffer, s->sign > 0 ? '+' : '-', s->sign > 0 ? "1.5" : "0.5"));
        if (o.fullLadders && s->floorK)
            for (int k = 1; k < *s->floorK; ++k)
                if (s->rungs[k].killers.empty())
                    fmt::print("  note: {} [{}] rung k={} survives below the floor: detection is not monotone here\n",
                               s->ladder->name, s->framebuffer, k);
    }

    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    fmt::print("\n{} glint check runs in {:.1f} s ({} side by side)\n", pool.runs(), seconds, o.jobs);
    for (const std::string& b : broken) fmt::print("BROKEN  {}\n", b);
    for (const std::string& f : failures) fmt::print("FAIL    {}\n", f);
    if (!o.keep && broken.empty()) fs::remove_all(dir);
    if (!broken.empty()) return 2;
    if (!failures.empty() && !o.table) return 1;
    fmt::print("{}\n", failures.empty() ? "mutation self-test: every assertion holds"
                                        : "mutation self-test: assertions fail (--table: not counted)");
    return 0;
}

}  // namespace
}  // namespace glint::mutation

int main(int argc, char** argv) { return glint::mutation::run(argc, argv); }

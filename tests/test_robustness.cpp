// docs/formats.md, bad input: every command on every file of the bad-input corpus (tests/data/bad, made
// by tests/data/make_bad_corpus.py, plus whatever the fuzzers found, tests/data/fuzz-found)
// either succeeds with a valid result or exits 1 with one line naming the file; never a
// signal, never a partial or temporary file left behind, never a hang. Damaged, truncated and
// version-mismatched .lodseq files are made here from a real one.
#include "lodlab/io.h"
#include "lodlab/lodseq.h"
#include "lodlab/scene.h"
#include "lodlab/sequence.h"
#include "test_util.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <csignal>
#include <dirent.h>
#include <fcntl.h>
#include <fstream>

using namespace lod;
using namespace lodtest;

namespace {

std::string data_dir() { return std::string(LODLAB_TEST_DATA); }

std::vector<std::string> list_dir(const std::string& dir) {
    std::vector<std::string> names;
    if (DIR* d = opendir(dir.c_str())) {
        while (dirent* e = readdir(d)) {
            std::string n = e->d_name;
            if (n != "." && n != "..") names.push_back(n);
        }
        closedir(d);
    }
    std::sort(names.begin(), names.end());
    return names;
}

void write_bytes(const std::string& path, const std::string& bytes) {
    std::ofstream(path, std::ios::binary).write(bytes.data(), std::streamsize(bytes.size()));
}

// The generated .lodseq cases, written once into one directory.
std::string lodseq_cases_dir() {
    static std::string dir = [] {
        std::string d = temp_dir();
        std::string good = d + "/good.lodseq";
        // built at every start of the test program (the corpus is listed then): the plain reading,
        // quicker than the default fold budget, which these damaged files are not about
        CommandResult r =
            run(lodlab() + " build " + asset("cow.off") + " --methods dclod,qem --fold-budget off -o " + good);
        if (r.exit_code != 0) return d;
        std::string bytes = read_file(good);
        write_bytes(d + "/ok_good.lodseq", bytes);
        std::string damaged = bytes;
        damaged[damaged.size() / 2] ^= 0x5a;
        write_bytes(d + "/damaged_middle.lodseq", damaged);
        damaged = bytes;
        damaged[damaged.size() - 1] ^= 1;
        write_bytes(d + "/damaged_checksum.lodseq", damaged);
        for (size_t cut : {size_t(8), size_t(12), size_t(100), bytes.size() / 3, bytes.size() - 8, bytes.size() - 1})
            write_bytes(d + "/truncated_" + std::to_string(cut) + ".lodseq", bytes.substr(0, cut));
        std::string version = bytes;
        version[8] = char(version[8] + 1);
        write_bytes(d + "/version_mismatch.lodseq", version);
        std::remove(good.c_str());
        return d;
    }();
    return dir;
}

std::vector<std::string> corpus() {
    std::vector<std::string> files;
    for (const std::string& n : list_dir(data_dir() + "/bad"))
        if (n.find('.') != std::string::npos && file_extension(n) != "py") files.push_back(data_dir() + "/bad/" + n);
    for (const std::string& n : list_dir(data_dir() + "/fuzz-found"))
        if (n.find('.') != std::string::npos) files.push_back(data_dir() + "/fuzz-found/" + n);
    for (const std::string& n : list_dir(lodseq_cases_dir()))
        files.push_back(lodseq_cases_dir() + "/" + n);
    return files;
}

std::string base_name(const std::string& path) { return path.substr(path.find_last_of('/') + 1); }

struct Outcome {
    int code;
    std::string err;
    std::vector<std::string> left; // files in the output directory afterwards
};

Outcome attempt(const std::string& command, const std::string& out_dir) {
    // `timeout` turns a hang into exit 124, which no check below accepts. The slowest command
    // here is Metro of the cow against a fuzz-found PLY whose 12 triangles reach 1e19: from
    // there every one of the cow's triangles is equally near in double precision, so each
    // query examines all of them (the least index wins a tie), 5.4 s in a release build and
    // 14.6 s under the sanitizers on a free core; 60 s leaves room for a busy one.
    CommandResult r = run("timeout 60 " + command);
    return {r.exit_code, r.err, list_dir(out_dir)};
}

// Exit 0 with exactly `expected` in the directory, or exit 1 with one line naming the file and
// nothing in the directory.
void check(const Outcome& o, const std::string& file, const std::string& what, const std::string& expected) {
    SCOPED_TRACE(what + " on " + file);
    ASSERT_TRUE(o.code == 0 || o.code == 1) << "exit " << o.code << ": " << o.err;
    if (o.code == 1) {
        EXPECT_EQ(std::count(o.err.begin(), o.err.end(), '\n'), 1) << o.err;
        EXPECT_NE(o.err.find(file), std::string::npos) << "the error does not name the file: " << o.err;
        EXPECT_TRUE(o.left.empty()) << "left behind: " << o.left[0];
    } else if (!expected.empty()) {
        ASSERT_EQ(o.left.size(), 1u) << "expected only " << expected;
        EXPECT_EQ(o.left[0], expected);
    }
}

class BadInput : public ::testing::TestWithParam<std::string> {};

TEST_P(BadInput, EveryCommandAnswersCleanly) {
    const std::string file = GetParam();
    const std::string name = base_name(file);
    const bool must_work = name.rfind("ok_", 0) == 0;
    const bool is_lodseq = name.size() > 7 && name.substr(name.size() - 7) == ".lodseq";

    std::string dir = temp_dir();
    Outcome info = attempt(lodlab() + " info " + file, dir);
    check(info, file, "info", "");
    if (must_work) {
        EXPECT_EQ(info.code, 0) << info.err;
    }

    if (!is_lodseq) {
        Outcome s = attempt(lodlab() + " simplify " + file + " --percent 50 -o " + dir + "/out.obj", dir);
        check(s, file, "simplify", "out.obj");
        if (s.code == 0) {
            EXPECT_NO_THROW(read_mesh(dir + "/out.obj"));
        }
        if (must_work) {
            EXPECT_EQ(s.code, 0) << s.err;
        }
        std::remove((dir + "/out.obj").c_str());

        // from glTF to glTF the scene is kept (lodlab/scene.h): its own reader and writer
        std::string ext = file.substr(file.find_last_of('.') + 1);
        if (ext == "gltf" || ext == "glb") {
            Outcome g = attempt(lodlab() + " simplify " + file + " --percent 50 -o " + dir + "/out.glb", dir);
            check(g, file, "simplify, scene kept", "out.glb");
            if (g.code == 0) {
                EXPECT_NO_THROW(GltfScene::read(dir + "/out.glb"));
            }
            if (must_work) {
                EXPECT_EQ(g.code, 0) << g.err;
            }
            std::remove((dir + "/out.glb").c_str());
        }

        Outcome b = attempt(lodlab() + " build " + file + " --methods dclod,qem -o " + dir + "/out.lodseq", dir);
        check(b, file, "build", "out.lodseq");
        if (b.code == 0) {
            EXPECT_NO_THROW(read_lodseq(dir + "/out.lodseq"));
        }
        if (must_work) {
            EXPECT_EQ(b.code, 0) << b.err;
        }
        std::remove((dir + "/out.lodseq").c_str());

        // few samples: this is about answering cleanly, not about the distance (the default,
        // 1 M a direction, takes too long under the sanitizers)
        Outcome m = attempt(lodlab() + " metro " + file + " " + file + " --samples 20000", dir);
        check(m, file, "metro", "");
        if (must_work) {
            EXPECT_EQ(m.code, 0) << m.err;
        }
        Outcome m2 = attempt(lodlab() + " metro " + asset("cow.off") + " " + file + " --samples 20000", dir);
        check(m2, file, "metro against the cow", "");
    }

    Outcome e = attempt(lodlab() + " extract " + file + " --percent 50 -o " + dir + "/level.obj", dir);
    check(e, file, "extract", "level.obj");
    if (is_lodseq && must_work) {
        EXPECT_EQ(e.code, 0) << e.err;
    }
    if (!is_lodseq) {
        EXPECT_EQ(e.code, 1) << "extract takes a .lodseq";
    }
    std::remove((dir + "/level.obj").c_str());

#ifdef LODVIEW_BINARY
    Outcome v = attempt(
        std::string(LODVIEW_BINARY) + " --headless --mesh " + file + " --size 64x48 --out " + dir + "/shot.png", dir);
    // the viewer writes a JSON sidecar beside the PNG
    if (v.code == 0) {
        EXPECT_NE(std::find(v.left.begin(), v.left.end(), "shot.png"), v.left.end());
        v.left.clear();
    }
    check(v, file, "lodview --headless", "");
    if (must_work) {
        EXPECT_EQ(v.code, 0) << v.err;
    }
#endif
}

std::string param_name(const ::testing::TestParamInfo<std::string>& info) {
    std::string n = base_name(info.param);
    for (char& c : n)
        if (!std::isalnum((unsigned char)c)) c = '_';
    return n;
}

INSTANTIATE_TEST_SUITE_P(Corpus, BadInput, ::testing::ValuesIn(corpus()), param_name);

TEST(BadInputCorpus, IsLargeEnough) {
    // at least 30 files, covering each kind of damage
    EXPECT_GE(list_dir(data_dir() + "/bad").size(), 30u);
    EXPECT_GE(list_dir(lodseq_cases_dir()).size(), 8u);
}

} // namespace

namespace {

// Starts `args`, sends SIGINT after `delay_ms`, returns the wait status.
int interrupt_after(const std::vector<std::string>& args, int delay_ms) {
    pid_t pid = fork();
    if (pid == 0) {
        int devnull = open("/dev/null", O_WRONLY);
        dup2(devnull, 1);
        dup2(devnull, 2);
        std::vector<char*> argv;
        for (const std::string& a : args)
            argv.push_back(const_cast<char*>(a.c_str()));
        argv.push_back(nullptr);
        execv(argv[0], argv.data());
        _exit(127);
    }
    usleep(useconds_t(delay_ms) * 1000);
    kill(pid, SIGINT);
    int status = 0;
    waitpid(pid, &status, 0);
    return status;
}

} // namespace

TEST(Interrupt, CtrlCLeavesNoPartialFile) {
    // A 1.15 M-triangle sheet: reading, simplifying and writing each take long enough to be
    // interrupted in the middle of.
    std::string dir = temp_dir();
    std::string input = dir + "/sheet.ply";
    write_mesh(input, grid(760, 0.05f));
    for (const char* command : {"simplify", "build"}) {
        for (int delay : {50, 400, 1200, 2500}) {
            SCOPED_TRACE(std::string(command) + " interrupted after " + std::to_string(delay) + " ms");
            std::string out = dir + (std::string(command) == "build" ? "/out.lodseq" : "/out.ply");
            int status = interrupt_after({lodlab(), command, input, "-o", out}, delay);
            std::vector<std::string> left = list_dir(dir);
            bool finished = WIFEXITED(status) && WEXITSTATUS(status) == 0;
            if (finished) {
                // it was done before the signal came: the output is whole
                ASSERT_EQ(left.size(), 2u);
                if (std::string(command) == "build")
                    EXPECT_NO_THROW(read_lodseq(out));
                else
                    EXPECT_NO_THROW(read_mesh(out));
                std::remove(out.c_str());
            } else {
                EXPECT_TRUE((WIFEXITED(status) && WEXITSTATUS(status) == 1) ||
                            (WIFSIGNALED(status) && WTERMSIG(status) == SIGINT))
                    << "status " << status;
                ASSERT_EQ(left.size(), 1u) << "left behind: " << left.back();
            }
        }
    }
}

// cracks.csv: what the writer streams, the reader gives back, and logs written before the
// sigma_bending_pa column still read.
#include <gtest/gtest.h>

#include "core/error.hpp"
#include "io/crack_log.hpp"
#include "support/command.hpp"

namespace crushlab {
namespace {

class CrackLog : public test::FolderTest {
protected:
    CrackLog() : FolderTest("crushlab_crack_log_") {}
};

TEST_F(CrackLog, ReadsBackWhatItWrote) {
    CrackEvent e;
    e.step = 12;
    e.ball1 = 3;
    e.ball2 = 9;
    e.mode = CrackMode::Shear;
    e.position_m = {1e-3, -2e-3, 0.25};
    e.normal = {0.6, 0.0, 0.8};
    e.size_m = 5e-4;
    e.sigma_pa = -1.5e6;
    e.sigma_bending_pa = 2.25e6;
    const std::string path = (dir_ / "cracks.csv").string();
    {
        CrackLogWriter w(path);
        w.write({e}, {1234.5, 6e-4});
    }
    const std::vector<CrackRecord> r = read_crack_log(path);
    ASSERT_EQ(r.size(), 1u);
    EXPECT_EQ(r[0].step, 12u);
    EXPECT_EQ(r[0].ball2, 9u);
    EXPECT_TRUE(r[0].shear);
    EXPECT_EQ(r[0].position_m.z, 0.25);
    EXPECT_EQ(r[0].normal.x, 0.6);
    EXPECT_EQ(r[0].sigma_pa, -1.5e6);
    EXPECT_EQ(r[0].sigma_bending_pa, 2.25e6);
    EXPECT_EQ(r[0].load_force_n, 1234.5);
    EXPECT_EQ(r[0].load_displacement_m, 6e-4);
}

TEST_F(CrackLog, ReadsALogWrittenBeforeTheBendingColumn) {
    // A row of a full-size ball-plane log of 2026-12-18, as written then.
    const auto path = write("cracks.csv",
                            "step,time_s,joint,ball1_id,ball2_id,element,mode,x_m,y_m,z_m,normal_x,normal_y,normal_z,"
                            "size_m,sigma_pa,tau_pa,energy_j,load_force_n,load_displacement_m\n"
                            "7348,0.00075089,6631,1323,1329,1,tension,-0.0032526,-0.0170619,-0.0497303,0.9083545,"
                            "0.4178847,-0.0162625,0.00057576,4000099.87,376334.27,2.77e-07,10558.66,7.5099e-05\n");
    const std::vector<CrackRecord> r = read_crack_log(path.string());
    ASSERT_EQ(r.size(), 1u);
    EXPECT_EQ(r[0].ball1, 1323u);
    EXPECT_EQ(r[0].sigma_pa, 4000099.87);
    EXPECT_EQ(r[0].sigma_bending_pa, 0.0);
    EXPECT_EQ(r[0].load_force_n, 10558.66);
    EXPECT_EQ(r[0].load_displacement_m, 7.5099e-05);
}

TEST_F(CrackLog, NamesTheLineOfARowWithTheWrongCellCount) {
    const auto path = write("cracks.csv", std::string(CrackLogWriter::header()) + "\n1,2,3\n");
    try {
        read_crack_log(path.string());
        FAIL() << "a short row was read";
    } catch (const InputError& e) {
        EXPECT_EQ(e.line(), 2);
        EXPECT_NE(std::string(e.what()).find("not 20"), std::string::npos) << e.what();
    }
}

}  // namespace
}  // namespace crushlab

import numpy as np, time
from drake_walk.gait import GaitParameters
from drake_walk.gait.online_footsteps import StepLimits
from drake_walk.gait.online_walk import initial_walk_state, advance_walk
g = GaitParameters()
lim = StepLimits.for_robot([(0.22, 0.12)]*2, g)
print(lim, lim.command_bounds(1.0))
cmds = [(0,(0,0,0)),(1.0,(0.2,0,0)),(5.0,(0,0,0.3)),(9.0,(0,0.05,0)),(12.0,(-0.1,0,0)),(15.0,(0,0,0))]
st = initial_walk_state((0,0.09,0),(0,-0.09,0), g)
dt=0.005
pieces=[]
t=0.0; ts=[]; com=[]; vel=[]; zmp=[]
cost=[]
while t < 21:
    u = [c for tt,c in cmds if tt <= t+1e-9][-1]
    u = lim.clip(u, g.step_period)
    old = st.piece
    t0=time.perf_counter()
    st = advance_walk(st, t, dt, u, g, lim)
    if st.piece is not old:
        cost.append(time.perf_counter()-t0)
        pieces.append((t, st.piece))
    s = st.piece.plan.sample(t)
    ts.append(t); com.append(s.com); vel.append(s.com_velocity); zmp.append(s.zmp)
    t = round(t+dt, 9)
com=np.array(com); vel=np.array(vel)
print("replans", st.replans, "rejected", st.rejected, "max jump", st.max_jump, "max d", st.max_zmp_offset)
print("pieces", len(pieces), "cost ms max/median", max(cost)*1e3, np.median(cost)*1e3)
print("final com", com[-1], vel[-1], "ref", st.reference)
print("max step of com between ticks", np.abs(np.diff(com,axis=0)).max(), "max vel diff", np.abs(np.diff(vel,axis=0)).max())
print(st.piece.footsteps.final_left, st.piece.footsteps.final_right)

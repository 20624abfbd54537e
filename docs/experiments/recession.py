import numpy as np, sys
sys.path.insert(0, __import__('os').path.dirname(__file__)); from sdpa import *
m,bs,c,G=read(sys.argv[1])
# aux: max sum_i d_i tr(G_i) s.t. sum d_i G_i >= 0, c'd = 0 (two LP rows), 1 - sum d_i tr G_i >= 0
tr=np.array([sum(np.trace(Gb) for Gb in G[i]) for i in range(1,m+1)])
bs2=bs+[-3]
G2=[[Gb.copy() for Gb in G[i]]+[np.zeros((3,3))] for i in range(m+1)]
for b in range(len(bs)): G2[0][b][:]=0
for i in range(1,m+1):
    G2[i][-1][0,0]=c[i-1]; G2[i][-1][1,1]=-c[i-1]; G2[i][-1][2,2]=-tr[i-1]
G2[0][-1][2,2]=-1.0
write('/tmp/aux.dat-s',bs2,-tr,G2)
y,out=csdp('/tmp/aux.dat-s')
print(out.strip().split('\n')[-8:])
print('tr G(d) =', tr@y, ' c.d =', c@y)
for b in range(len(bs)):
    D=sum(y[i-1]*G[i][b] for i in range(1,m+1))
    ev=np.linalg.eigvalsh(D)
    print('block',b,'size',bs[b],'eig of G(d):', np.array2string(ev[::-1][:12],precision=2))
np.save('/tmp/d.npy',y)

import numpy as np, sys, subprocess
sys.path.insert(0, __import__('os').path.dirname(__file__)); from sdpa import *
m,bs,c,G=read(sys.argv[1])
subprocess.run(['csdp',sys.argv[1],'/tmp/sol.txt'],capture_output=True)
# CSDP solution file: y line, then entries "1 b i j v" for Z (matrix 1) and "2 b i j v" for X (matrix 2)
L=open('/tmp/sol.txt').read().split('\n')
y=np.array([float(v) for v in L[0].split()])
X=[np.zeros((abs(b),abs(b))) for b in bs]
for l in L[1:]:
    t=l.split()
    if len(t)==5 and t[0]=='2':
        b,i,j,v=int(t[1])-1,int(t[2])-1,int(t[3])-1,float(t[4]); X[b][i,j]=v; X[b][j,i]=v
print('csdp primal obj c.y =', c@y, ' dual tr(G0 X)=', sum(np.sum(G[0][b]*X[b]) for b in range(len(bs))))
for b in range(len(bs)): print('block',b,'eig X:', np.array2string(np.linalg.eigvalsh(X[b])[::-1],precision=1))
# slack Z = sum y_i G_i - G_0 must be PSD (primal feasibility in SDPA terms)
for b in range(len(bs)):
    Z=sum(y[i-1]*G[i][b] for i in range(1,m+1))-G[0][b]; print('block',b,'min eig Z', np.linalg.eigvalsh(Z).min())
def project(tau):
    Vs=[]; 
    for b in range(len(bs)):
        w,V=np.linalg.eigh(X[b]); keep=w>tau*w.max(); Vs.append(V[:,keep])
    # unknowns: W_b symmetric r_b x r_b ; equations tr(G_i V W V') = c_i
    cols=[]; idx=[]
    for b,V in enumerate(Vs):
        r=V.shape[1]
        for p in range(r):
            for q in range(p,r):
                E=np.zeros((r,r)); E[p,q]=1; E[q,p]=1
                cols.append(np.array([np.sum(G[i][b]*(V@E@V.T)) for i in range(1,m+1)])); idx.append((b,p,q))
    A=np.array(cols).T
    W0=[V.T@X[b]@V for b,V in enumerate(Vs)]
    w0=np.array([W0[b][p,q] for (b,p,q) in idx])
    res=c-A@w0
    dw,*_=np.linalg.lstsq(A,res,rcond=None)
    w=w0+dw
    Ws=[np.zeros_like(W) for W in W0]
    for k,(b,p,q) in enumerate(idx): Ws[b][p,q]=w[k]; Ws[b][q,p]=w[k]
    Y=[Vs[b]@Ws[b]@Vs[b].T for b in range(len(bs))]
    r2=c-np.array([sum(np.sum(G[i][b]*Y[b]) for b in range(len(bs))) for i in range(1,m+1)])
    mins=[np.linalg.eigvalsh(Ws[b]).min() for b in range(len(bs))]
    bound=sum(np.sum(G[0][b]*Y[b]) for b in range(len(bs)))
    print(f'tau {tau:.0e} ranks {[V.shape[1] for V in Vs]} residual before {np.linalg.norm(res):.2e} after {np.linalg.norm(r2):.2e} min eig W {mins} bound {bound:.12e}')
for tau in [1e-12,1e-10,1e-8,1e-6,1e-4]: project(tau)
